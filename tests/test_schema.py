"""Tests of gesture_gym/schema.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from gesture_gym import schema

# Hardening: #30 class 6 (and 11's report escaping): report and `eval
# --list` on damaged JSON. Each file is checked once against its schema where it comes in
# (gesture_gym/schema.py): a --results file the user names is refused in one line (exit 2); a damaged session
# record or manifest is left out with one line; hostile names are escaped in the page; long series are
# thinned.


@pytest.fixture
def _data(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("GESTURE_GYM_DATA", str(tmp_path / "data"))
    return tmp_path / "data"


@pytest.mark.hardening
@pytest.mark.usefixtures("_data")
@pytest.mark.parametrize("value,ok", [(1, True), (1.5, True), (True, False), ("1", False),
                                      (float("nan"), False), (10**400, False), (None, False)])
def test_a_number_of_the_schema(value, ok: bool) -> None:
    assert (schema.check(value, schema.NUM) is None) is ok


# Properties: #30: property-based tests (Hypothesis) over the pure parts:
# the mapper, the One Euro filter, calibration, scoring and who won, the custom envs' step contract, the
# results and session schemas. No exception but the documented ones; outputs finite and inside their spaces;
# round trips exact.


FAST = settings(max_examples=60, deadline=None, database=None,  # no .hypothesis/ folder in the checkout
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])


steps = st.lists(st.tuples(st.floats(-20, 0), st.booleans()), min_size=1, max_size=50)


json_values = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=8),
    lambda kids: st.lists(kids, max_size=4) | st.dictionaries(st.text(max_size=6), kids, max_size=4),
    max_leaves=30)


num = st.floats(-1e9, 1e9, allow_nan=False)


step = st.fixed_dictionaries({"t": st.floats(0, 1e4), "reward": num})


lane = st.fixed_dictionaries({"owner": st.text(max_size=10), "steps": st.lists(step, max_size=5),
                              "score": st.fixed_dictionaries({"return": num, "upright_s": num})})


results = st.fixed_dictionaries({"turns": st.lists(st.fixed_dictionaries({
    "round": st.integers(1, 100), "finished": st.booleans(), "lanes": st.lists(lane, max_size=3)}), max_size=3),
    "env": st.text(max_size=10), "mode": st.sampled_from(["versus", "solo"])})


standing = st.fixed_dictionaries({"rank": st.integers(1, 50), "name": st.text(max_size=12),
                                  "label": st.text(max_size=6), "points": num, "wins": st.integers(0, 99),
                                  "mean": num, "std": num, "min": num, "max": num})


@pytest.mark.property
@FAST
@given(value=json_values, extra=st.dictionaries(st.sampled_from(["turns", "env", "outcome", "standings",
                                                                  "league", "partial"]), json_values))
def test_the_schemas_answer_anything_with_none_or_a_reason(value, extra) -> None:
    for s in (schema.RESULTS, schema.LEAGUE, schema.KEPT):
        for v in (value, extra):
            problem = schema.check(v, s)
            assert problem is None or (isinstance(problem, str) and problem)


@pytest.mark.property
@FAST
@given(doc=results)
def test_a_results_file_the_game_could_write_fits_and_round_trips(doc, tmp_path_factory) -> None:
    assert schema.check(doc, schema.RESULTS) is None
    path = tmp_path_factory.mktemp("r") / "r.json"
    path.write_text(json.dumps(doc))
    assert schema.load(path, schema.RESULTS) == doc


@pytest.mark.property
@FAST
@given(rows=st.lists(standing, max_size=5), seeds=st.tuples(st.integers(0, 2**31), st.integers(0, 2**31)))
def test_a_league_record_fits_its_schema(rows, seeds) -> None:
    assert schema.check({"standings": rows, "seeds": list(seeds), "episodes": 3}, schema.LEAGUE) is None
