"""#30: property-based tests (Hypothesis) over the pure parts: the mapper, the One Euro filter,
calibration, scoring and who won, the custom envs' step contract, the results and session schemas.
No exception but the documented ones; outputs finite and inside their spaces; round trips exact."""

from __future__ import annotations

import json
import math

import gymnasium as gym
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from gesture_gym import schema
from gesture_gym.control import mappings
from gesture_gym.control.calibration import Calibration, Calibrator
from gesture_gym.control.filters import OneEuroFilter
from gesture_gym.control.mapper import GestureMapper, MapperConfig
from gesture_gym.envs import ACROBOT_CONTINUOUS_ID, CARTPOLE_CONTINUOUS_ID, CSTR_ID, HVAC_ID
from gesture_gym.errors import printable
from gesture_gym.game.outcome import DECIDED, race
from gesture_gym.game.scoring import Score

FAST = settings(max_examples=60, deadline=None, database=None,  # no .hypothesis/ folder in the checkout
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
finite = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False)
coordinate = st.floats(-0.5, 1.5, allow_nan=False)
hand = st.lists(st.lists(coordinate, min_size=3, max_size=3), min_size=21, max_size=21).map(np.array)
frame = st.one_of(st.none(), hand, hand.map(lambda a: np.where(a > 1.2, np.nan, a)))


@FAST
@given(mapping=st.sampled_from(list(mappings.MAPPINGS)), frames=st.lists(frame, min_size=1, max_size=40),
       gaps=st.lists(st.floats(0.0, 0.5), min_size=40, max_size=40),
       gain=st.floats(0.1, 5.0), dead=st.floats(0.0, 0.5), rate=st.one_of(st.none(), st.floats(0.1, 50)))
def test_the_mapper_stays_in_its_range_whatever_the_hand(mapping, frames, gaps, gain, dead, rate) -> None:
    low, high = np.array([-2.0]), np.array([3.0])
    mapper = GestureMapper(low, high, MapperConfig(mapping=mapping, gain=gain, dead_zone=dead, max_rate=rate))
    t, last = 0.0, None
    for f, gap in zip(frames, gaps, strict=False):
        t += gap
        out = mapper.update(t, f)
        assert -1.0 <= out.value <= 1.0 and math.isfinite(out.value)
        assert np.all(np.isfinite(out.action)) and np.all(low <= out.action) and np.all(out.action <= high)
        assert out.state in ("tracking", "holding", "lost")
        if rate is not None and last is not None:
            assert abs(out.value - last) <= rate * gap + 1e-9  # the one rate limit
        last = out.value


@FAST
@given(xs=st.lists(finite, min_size=1, max_size=60), gaps=st.lists(st.floats(1e-3, 1.0), min_size=60,
                                                                        max_size=60),
       cutoff=st.floats(0.01, 30.0), beta=st.floats(0.0, 5.0))
def test_the_one_euro_filter_never_leaves_the_range_of_its_inputs(xs, gaps, cutoff, beta) -> None:
    f, t = OneEuroFilter(cutoff, beta), 0.0
    for x, gap in zip(xs, gaps, strict=False):
        t += gap
        y = f(x, t)
        assert math.isfinite(y)
        assert min(xs) - 1e-6 * (1 + abs(min(xs))) <= y <= max(xs) + 1e-6 * (1 + abs(max(xs)))


@FAST
@given(mapping=st.sampled_from(list(mappings.MAPPINGS)),
       features=st.lists(st.one_of(st.none(), st.just(float("nan")), st.floats(-10, 10)), min_size=1,
                         max_size=80))
def test_calibration_gives_a_finite_neutral_and_a_floored_span(mapping, features) -> None:
    cal = Calibrator(1.0, mapping)
    for k, x in enumerate(features):
        cal.add(k / 30, x)
    if not any(x is not None and math.isfinite(x) for x in features):
        with pytest.raises(ValueError, match="no hand"):
            cal.result()
        return
    c = cal.result()
    assert math.isfinite(c.neutral) and c.span >= mappings.get(mapping).min_span
    assert c.normalise(c.neutral) == 0.0


@FAST
@given(neutral=finite, span=st.floats(1e-3, 1e3), v=st.floats(-5, 5))
def test_calibration_round_trips(neutral, span, v) -> None:
    c = Calibration(neutral, span)
    assert c.normalise(neutral + v * span) == pytest.approx(v, abs=1e-6 * (1 + abs(neutral) / span))


steps = st.lists(st.tuples(st.floats(-20, 0), st.booleans()), min_size=1, max_size=50)


def _score(env: str, rows) -> Score:
    s = Score.for_env(env, 0.05)
    for r, term in rows:
        s.add(np.array([1.0, 0.0, 0.0, 0.0]) if env == "cartpole" else np.array([1.0, 0.0, 0.0]), r, term)
    return s


@FAST
@given(env=st.sampled_from(["pendulum", "cartpole"]), a=steps, b=steps,
       wins=st.tuples(st.integers(0, 3), st.integers(0, 3)))
def test_scores_add_up_and_the_outcome_is_symmetric(env, a, b, wins) -> None:
    sa, sb = _score(env, a), _score(env, b)
    assert sa.ret == pytest.approx(sum(r for r, _ in a)) and sa.steps == len(a)
    assert sa.falls == sum(t for _, t in a) and 0 <= sa.upright_steps <= sa.steps
    total = Score.total([sa, sb])
    assert total.ret == pytest.approx(sa.ret + sb.ret) and total.steps == sa.steps + sb.steps
    played = max(1, sum(wins))
    one = race({"p1": sa, "agent": sb}, {"p1": wins[0], "agent": wins[1]}, played)
    other = race({"p1": sb, "agent": sa}, {"p1": wins[1], "agent": wins[0]}, played)
    assert one.decided in DECIDED and one.decided == other.decided
    swap = {"p1": "agent", "agent": "p1", None: None}
    assert other.winner == swap[one.winner]
    if one.winner is not None:
        loser = swap[one.winner]
        assert one.rounds_won.get(one.winner, 0) >= one.rounds_won.get(loser, 0)


ENV_IDS = [CARTPOLE_CONTINUOUS_ID, CSTR_ID, ACROBOT_CONTINUOUS_ID, HVAC_ID]


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_the_step_contract_of_our_envs(env_id: str) -> None:
    env = gym.make(env_id)

    @settings(max_examples=15, deadline=None, database=None)
    @given(seed=st.integers(0, 2**31 - 1), actions=st.lists(st.floats(-1, 1), min_size=1, max_size=30))
    def check(seed, actions) -> None:
        obs, info = env.reset(seed=seed)
        assert env.observation_space.contains(obs) and isinstance(info, dict)
        low, high = env.action_space.low, env.action_space.high
        for u in actions:
            a = (low + (u + 1) / 2 * (high - low)).astype(env.action_space.dtype)
            obs, reward, terminated, truncated, info = env.step(a)
            assert env.observation_space.contains(obs), obs
            assert math.isfinite(reward) and isinstance(terminated, bool) and isinstance(truncated, bool)
            if terminated or truncated:
                break

    try:
        check()
    finally:
        env.close()


json_values = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=8),
    lambda kids: st.lists(kids, max_size=4) | st.dictionaries(st.text(max_size=6), kids, max_size=4),
    max_leaves=30)


@FAST
@given(value=json_values, extra=st.dictionaries(st.sampled_from(["turns", "env", "outcome", "standings",
                                                                  "league", "partial"]), json_values))
def test_the_schemas_answer_anything_with_none_or_a_reason(value, extra) -> None:
    for s in (schema.RESULTS, schema.LEAGUE, schema.KEPT):
        for v in (value, extra):
            problem = schema.check(v, s)
            assert problem is None or (isinstance(problem, str) and problem)


num = st.floats(-1e9, 1e9, allow_nan=False)
step = st.fixed_dictionaries({"t": st.floats(0, 1e4), "reward": num})
lane = st.fixed_dictionaries({"owner": st.text(max_size=10), "steps": st.lists(step, max_size=5),
                              "score": st.fixed_dictionaries({"return": num, "upright_s": num})})
results = st.fixed_dictionaries({"turns": st.lists(st.fixed_dictionaries({
    "round": st.integers(1, 100), "finished": st.booleans(), "lanes": st.lists(lane, max_size=3)}), max_size=3),
    "env": st.text(max_size=10), "mode": st.sampled_from(["versus", "solo"])})


@FAST
@given(doc=results)
def test_a_results_file_the_game_could_write_fits_and_round_trips(doc, tmp_path_factory) -> None:
    assert schema.check(doc, schema.RESULTS) is None
    path = tmp_path_factory.mktemp("r") / "r.json"
    path.write_text(json.dumps(doc))
    assert schema.load(path, schema.RESULTS) == doc


standing = st.fixed_dictionaries({"rank": st.integers(1, 50), "name": st.text(max_size=12),
                                  "label": st.text(max_size=6), "points": num, "wins": st.integers(0, 99),
                                  "mean": num, "std": num, "min": num, "max": num})


@FAST
@given(rows=st.lists(standing, max_size=5), seeds=st.tuples(st.integers(0, 2**31), st.integers(0, 2**31)))
def test_a_league_record_fits_its_schema(rows, seeds) -> None:
    assert schema.check({"standings": rows, "seeds": list(seeds), "episodes": 3}, schema.LEAGUE) is None


@FAST
@given(text=st.text())
def test_printable_leaves_no_control_character(text) -> None:
    out = printable(text)
    assert not any(ord(c) < 0x20 or 0x7F <= ord(c) < 0xA0 for c in out)
    if len(text) <= 2000 and all(ord(c) >= 0x20 and not 0x7F <= ord(c) < 0xA0 for c in text):
        assert out == text  # plain text is left as it is
