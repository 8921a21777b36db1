"""A sweep's grid (#14): `--grid noise=0.05,0.1,0.3 --grid gamma=0.95,0.99` x seeds, each run one
`gesture-gym train` run. Every value is checked by train's own checks (the settings' ranges, then
DDPGConfig itself) before Ray starts. Pure: no Ray, no training."""

from __future__ import annotations

import itertools
import math
import shlex
from dataclasses import dataclass

from gesture_gym.agents.ddpg_config import DDPGConfig
from gesture_gym.agents.settings import flag_of, settings_of
from gesture_gym.errors import UserError

BUG = "truncation_as_terminal"  # the page's bootstrap bug, an axis with values on/off
_ON, _OFF = ("on", "true", "1", "yes"), ("off", "false", "0", "no")
# every DDPG setting but the episodes (the sweep's own --episodes): field -> (flag, Setting)
AXES = {f.name: (flag_of(f, s), s) for f, s in settings_of(DDPGConfig) if f.name != "episodes"}
MAX_RUNS = 10_000  # a grid beyond this is a typo, not a sweep
ALIASES = {"bug": BUG, "truncation-as-terminal": BUG}


def axis_name(text: str) -> str:
    """`noise`, `actor-lr` or `actor_lr`, `bug` -> the DDPGConfig field."""
    key = ALIASES.get(text, text.replace("-", "_"))
    if key not in AXES:
        names = ", ".join(sorted(k.replace("_", "-") for k in AXES))
        raise UserError(f"--grid {text}=...: not a train setting; choose from {names}, bug")
    return key


def _value(key: str, text: str) -> object:
    s = AXES[key][1]
    shown = key.replace("_", "-")
    if s.kind is bool:
        if text.lower() in _ON:
            return True
        if text.lower() in _OFF:
            return False
        raise UserError(f"--grid {shown}: {text!r} is not on or off")
    try:
        if s.many:
            return tuple(s.parse(v) for v in text.split("x"))
        return s.parse(text)  # train's own check: kind, range and finiteness
    except ValueError as exc:
        hint = " (sizes like 64x64)" if s.many else ""
        raise UserError(f"--grid {shown}{hint}: {exc}") from None


def count_runs(axes: dict[str, list[object]], seeds: int) -> int:
    """How many runs the grid makes, refused beyond MAX_RUNS before any is built."""
    n = math.prod(len(v) for v in axes.values()) * seeds
    if n > MAX_RUNS:
        raise UserError(f"the grid makes {n:,} runs (more than {MAX_RUNS:,}): list fewer values "
                        "or seeds")
    return n


def check_settings(axes: dict[str, list[object]]) -> None:
    """Every combination as DDPGConfig checks it (e.g. --buffer-size below --batch-size)."""
    keys = list(axes)
    for combo in itertools.product(*(axes[k] for k in keys)):
        params = dict(zip(keys, combo, strict=True))
        try:
            DDPGConfig(**params)
        except ValueError as exc:
            shown = " ".join(f"{k.replace('_', '-')}={_show(v)}" for k, v in params.items())
            raise UserError(f"--grid: the setting {shown} is not a valid run ({exc}): drop "
                            "that value") from None


def parse_axes(items: list[str]) -> dict[str, list[object]]:
    """`["noise=0.05,0.1", "bug=off,on"]` -> {"noise": [0.05, 0.1], "truncation_as_terminal": [False, True]}."""
    axes: dict[str, list[object]] = {}
    for item in items:
        name, sep, values = item.partition("=")
        if not sep or not values.strip(","):
            raise UserError(f"--grid {item!r}: write NAME=V1,V2,... e.g. --grid noise=0.05,0.1,0.3")
        key = axis_name(name.strip())
        if key in axes:
            raise UserError(f"--grid {name}: given twice; list every value in one --grid")
        vals = [_value(key, v.strip()) for v in values.split(",") if v.strip()]
        if len(set(vals)) != len(vals):
            raise UserError(f"--grid {name}: a value is listed twice")
        axes[key] = vals
    return axes


def _show(value: object) -> str:
    if isinstance(value, bool):
        return "on" if value else "off"
    if isinstance(value, tuple):
        return "x".join(str(v) for v in value)
    return f"{value:g}" if isinstance(value, float) else str(value)


@dataclass(frozen=True)
class Run:
    """One setting x seed: its folder name and the `gesture-gym train` arguments that make it."""

    setting: str  # "noise=0.1 gamma=0.99"
    params: tuple[tuple[str, object], ...]
    seed: int
    argv: tuple[str, ...]  # after `gesture-gym`, without --out

    @property
    def folder(self) -> str:
        """A folder name per run: 'noise=0.1_gamma=0.99/seed0' (or 'default/seed0')."""
        return f"{self.setting.replace(' ', '_') or 'default'}/seed{self.seed}"

    def command(self, out: str) -> str:
        return shlex.join(["gesture-gym", *self.argv, "--out", out])


def train_argv(env: str, seed: int, episodes: int | None, params: dict[str, object],
               extra: tuple[str, ...] = ()) -> tuple[str, ...]:
    """The `train` arguments of one run (the same flags a user would type)."""
    argv = ["train", "--env", env, "--seed", str(seed)]
    if episodes is not None:
        argv += ["--episodes", str(episodes)]
    for key, value in params.items():
        flag = AXES[key][0]
        if isinstance(value, bool):
            argv += [flag] if value else []
        elif isinstance(value, tuple):
            argv += [flag, *(str(v) for v in value)]
        else:
            argv += [flag, str(value)]
    return (*argv, *extra)


def expand(env: str, axes: dict[str, list[object]], seeds: list[int], episodes: int | None,
           extra: tuple[str, ...] = ()) -> list[Run]:
    """Every combination of the axes (in the order given) x every seed, seed by seed: the first
    runs to finish cover every setting (a sweep stopped early still compares them all)."""
    keys = list(axes)
    runs = []
    for seed in seeds:
        for combo in itertools.product(*(axes[k] for k in keys)):
            params = dict(zip(keys, combo, strict=True))
            setting = " ".join(f"{'bug' if k == BUG else k.replace('_', '-')}={_show(v)}"
                               for k, v in params.items())
            runs.append(Run(setting, tuple(params.items()), seed,
                            train_argv(env, seed, episodes, params, extra)))
    return runs
