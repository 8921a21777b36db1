"""The hint for an optional extra fits how gesture-gym was installed: a checkout or a wheel."""

from __future__ import annotations

from pathlib import Path

import pytest
import tomllib
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from gesture_gym.errors import install_hint, printable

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


# Hardening: #30 class 11: what reaches the terminal. OpenCV's
# warnings (a stream's "Stream timeout triggered") stay off it, a 100 kB URL is not echoed whole, folder
# entries that are not plain files are listed as skipped, and names with terminal escape codes are printed
# escaped.


@pytest.mark.hardening
def test_printable_escapes_control_codes_and_cuts() -> None:
    assert printable("a\x1b]0;title\x07b\x1b[2J\r\n\x9b") == "a\\x1b]0;title\\x07b\\x1b[2J\\x0d\\x0a\\x9b"
    assert printable("é ☃ ok") == "é ☃ ok"
    assert len(printable("x" * 10_000)) < 2100


# Properties: #30: property-based tests (Hypothesis) over the pure parts:
# the mapper, the One Euro filter, calibration, scoring and who won, the custom envs' step contract, the
# results and session schemas. No exception but the documented ones; outputs finite and inside their spaces;
# round trips exact.


FAST = settings(max_examples=60, deadline=None, database=None,  # no .hypothesis/ folder in the checkout
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])


@pytest.mark.property
@FAST
@given(text=st.text())
def test_printable_leaves_no_control_character(text) -> None:
    out = printable(text)
    assert not any(ord(c) < 0x20 or 0x7F <= ord(c) < 0xA0 for c in out)
    if len(text) <= 2000 and all(ord(c) >= 0x20 and not 0x7F <= ord(c) < 0xA0 for c in text):
        assert out == text  # plain text is left as it is
