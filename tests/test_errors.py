"""The hint for an optional extra fits how gesture-gym was installed: a checkout or a wheel."""

from __future__ import annotations

from pathlib import Path

import pytest
import tomllib

from gesture_gym.errors import install_hint

EXTRAS = tomllib.loads((Path(__file__).parents[1] / "pyproject.toml").read_text())["project"][
    "optional-dependencies"]


@pytest.mark.parametrize("extra", ["box2d", "sweep"])
def test_a_checkout_installs_the_extra_editable(extra):
    assert install_hint(extra, checkout=True) == f'pip install -e ".[{extra}]"'
    assert install_hint(extra) == f'pip install -e ".[{extra}]"'  # these tests run from the checkout


def test_a_wheel_names_the_extras_own_requirements_from_pyproject():
    assert install_hint("box2d", checkout=False) == "pip install " + " ".join(EXTRAS["box2d"])
    sweep = install_hint("sweep", checkout=False)
    assert sweep == "pip install " + " ".join(f"'{r}'" for r in EXTRAS["sweep"])  # quoted for a shell
    assert "-e" not in sweep.split()


def test_an_unknown_extra_falls_back_to_the_checkout_form():
    assert install_hint("nonesuch", checkout=False) == 'pip install -e ".[nonesuch]"'
