"""Settings a teacher sets once, kept in the data folder (settings.json): `play` uses them by default,
its flags override them for one run."""

from __future__ import annotations

from pathlib import Path

from gesture_gym import paths
from gesture_gym.atomic import write_json
from gesture_gym.errors import UserError
from gesture_gym.schema import Bool, Obj, read_json

# each kept setting (all on / off) and what it does
SETTINGS = {
    "classroom": "play for a projector: larger type, the developer info line hidden, raw returns "
                 "tucked away (`play --no-classroom` turns it off for one run)",
    "landmarks-only": "keep no picture of a student: record keeps landmarks (.npz), replay's video and "
                      "play's screenshot draw no camera picture (--no-landmarks-only: off for one run)",
}
SCHEMA = Obj(may={name: Bool() for name in SETTINGS})
WORDS = {"on": True, "off": False}


def path() -> Path:
    """The settings file: DATA/settings.json."""
    return paths.data_dir() / "settings.json"


def kept() -> dict[str, bool]:
    """The kept settings (every one: off where the file does not say, or there is no file)."""
    out = dict.fromkeys(SETTINGS, False)
    if path().is_file():
        data = read_json(path(), SCHEMA, "a settings file",
                         "delete it, or set each again with `gesture-gym settings NAME on|off`")
        out.update({k: bool(v) for k, v in data.items() if k in SETTINGS})
    return out


def get(name: str) -> bool:
    """One kept setting."""
    return kept()[name]


def landmarks_only(given: bool | None) -> bool:
    """A run's --landmarks-only / --no-landmarks-only, else the kept setting."""
    return get("landmarks-only") if given is None else given


def keep(name: str, word: str) -> dict[str, bool]:
    """Set `name` 'on' or 'off' in the file (atomically; a damaged file is replaced); returns them all."""
    if name not in SETTINGS:
        raise UserError(f"no setting {name!r}: the settings are {', '.join(SETTINGS)}")
    if word not in WORDS:
        raise UserError(f"{name} is 'on' or 'off', not {word!r}")
    try:
        out = kept()
    except UserError:  # a damaged file: what it said cannot be read, so each setting starts off
        out = dict.fromkeys(SETTINGS, False)
    out[name] = WORDS[word]
    path().parent.mkdir(parents=True, exist_ok=True)
    write_json(path(), out)
    return out
