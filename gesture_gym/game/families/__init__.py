"""The env families' rules, found by the name an EnvSpec carries (`EnvSpec.family`).

A new family is a module here with a `Family` subclass (or instance) and one line in `FAMILIES`
below; an env whose family has no entry is scored by its return (`Family()`, named 'other').
"""

from __future__ import annotations

from gesture_gym import envs
from gesture_gym.game.families.base import Axis, Family, Figures
from gesture_gym.game.families.cartpole import CartPole
from gesture_gym.game.families.cstr import CSTR
from gesture_gym.game.families.hvac import HVAC
from gesture_gym.game.families.pendulum import Pendulum
from gesture_gym.game.families.returns import ACROBOT, BIPEDALWALKER, LUNARLANDER, MOUNTAINCAR

__all__ = ["DEFAULT", "FAMILIES", "Axis", "Family", "Figures", "get", "of_env", "register", "tab_envs"]

DEFAULT = Family()  # 'other': scored by the return
FAMILIES: dict[str, Family] = {}


def register(rules: Family) -> Family:
    """Add (or replace) a family's rules under its name; returns them."""
    FAMILIES[rules.name] = rules
    return rules


def get(name: str) -> Family:
    """The rules of the family called `name`, or the base rules (scored by the return)."""
    return FAMILIES.get(name, DEFAULT)


def of_env(env_name: str) -> Family:
    """The rules of the env called `env_name` (its spec's family)."""
    return get(envs.get_spec(env_name).family)


def tab_envs() -> list[str]:
    """The envs Tab cycles through: those of families Tab visits with a continuous action, the
    plain envs first, each group in the order the families were registered."""
    order = list(FAMILIES)
    specs = [s for s in envs.ENVS.values() if not s.discrete and get(s.family).tab and s.family in FAMILIES]
    return [s.name for s in sorted(specs, key=lambda s: (s.name != s.family, order.index(s.family)))]


for _rules in (Pendulum(), CartPole(), HVAC(), CSTR(), MOUNTAINCAR, ACROBOT, LUNARLANDER, BIPEDALWALKER):
    register(_rules)
