"""The contest's agent: a ladder level by number, a delay in ms, the fair setting."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from gesture_gym.agents.delay import DelayedActor
from gesture_gym.cli import main
from gesture_gym.errors import UserError
from gesture_gym.game import ladder
from gesture_gym.game.contest import (
    Contest,
    contest_opponent,
    delayed,
    policy_delay,
    reset_agent,
)
from gesture_gym.game.fair import FAIR_MS, agent_delay_ms, fair_steps
from gesture_gym.game.opponents import Opponent
from tests.game.opponents_kit import OBS, message, probe


@pytest.fixture(scope="module")
def folder(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("contest")
    assert main(["train", "--env", "pendulum", "--episodes", "2", "--out", str(root / "run"),
                 "--hidden", "16", "16", "--snapshot-at", "1", "--eval-episodes", "1"]) == 0
    assert main(["ladder", "--env", "pendulum", "--build", str(root / "run"), "--pick", "1",
                 "final", "--out", str(root / "ladder")]) == 0
    return root


def test_agent_level_picks_that_levels_policy(folder: Path, monkeypatch) -> None:
    monkeypatch.setattr(ladder, "ladder_dir", lambda: folder / "ladder")
    from gesture_gym.agents.policy import load_policy

    opp, lv = contest_opponent("pendulum", Contest(level=1))
    assert lv.level == 1 and opp.name == "agent level 1" and "level 1 of 2" in opp.note
    obs = np.array([0.3, 0.95, 0.1], np.float32)
    assert np.allclose(opp.act(obs), load_policy(folder / "run" / "pendulum-ep1.pt").act(obs))
    top, _ = contest_opponent("pendulum", Contest(level=2))
    assert not np.allclose(top.act(obs), opp.act(obs))
    with pytest.raises(UserError, match="--agent-level must be 1-2"):
        contest_opponent("pendulum", Contest(level=3))
    with pytest.raises(UserError, match="not both"):
        contest_opponent("pendulum", Contest(level=1), policy="x.pt")


def test_delayed_opponent_acts_on_what_it_saw_ms_ago() -> None:
    seen: list[float] = []
    base = Opponent("probe", lambda o: seen.append(float(o[2])) or np.zeros(1, np.float32))
    opp = delayed(base, "pendulum", 100.0)  # 2 steps of 50 ms
    assert "sees 100 ms late" in opp.note
    for k in range(5):
        opp.act(np.array([1.0, 0.0, float(k)], np.float32))
    assert seen == [0.0, 0.0, 0.0, 1.0, 2.0]
    reset_agent(opp.act)
    opp.act(np.array([1.0, 0.0, 7.0], np.float32))
    assert seen[-1] == 7.0
    assert delayed(base, "pendulum", 10.0) is base  # under half a step: no delay


def test_fair_is_measured_latency_plus_camera() -> None:
    assert pytest.approx(14.2 + 33.3) == FAIR_MS
    assert agent_delay_ms("fair") == FAIR_MS and agent_delay_ms("120") == 120.0
    assert (fair_steps(0.05), fair_steps(0.02)) == (1, 2)
    for bad in ("-5", "soon", "5000"):
        with pytest.raises(ValueError, match="--agent-delay"):
            agent_delay_ms(bad)


@pytest.fixture(scope="module")
def delay_trained_folder(tmp_path_factory) -> Path:
    """Two tiny policies trained by `gesture-gym train --delay-steps` (100 and 300 ms on Pendulum)."""
    root = tmp_path_factory.mktemp("delay-trained")
    for steps in (2, 6):
        assert main(["train", "--env", "pendulum", "--episodes", "1", "--out", str(root),
                     "--name", f"pendulum-delay{50 * steps}", "--hidden", "8", "8", "--delay-steps",
                     str(steps), "--eval-episodes", "1", "--force", "--snapshot-at", "1"]) == 0
    return root


def test_a_delay_picks_the_agent_trained_nearest_it(delay_trained_folder: Path, monkeypatch) -> None:
    from gesture_gym.agents import policy
    from gesture_gym.game.contest import delay_trained, trained_nearest
    from gesture_gym.game.ratings import file_hash

    monkeypatch.setattr(policy, "policies_dir", lambda: delay_trained_folder)
    fast, slow = (delay_trained_folder / f"pendulum-delay{ms}.pt" for ms in (100, 300))
    assert (delay_trained_folder / "pendulum-delay100-ep1.pt").is_file()  # a snapshot: not chosen
    assert delay_trained("pendulum") == {2: fast, 6: slow} and delay_trained("cartpole") == {}
    # 150 ms is 3 steps (nearer 2), 250 ms 5 (nearer 6), 200 ms 4 (as near both: the shorter)
    assert [trained_nearest("pendulum", ms) for ms in (100, 150, 200, 250, 300, 900)] == \
        [fast, fast, fast, slow, slow, slow]
    for ms, chosen, late in ((120.0, fast, 100), (260.0, slow, 300), (900.0, slow, 300)):
        opp, level = contest_opponent("pendulum", Contest(None, ms))
        assert level is None and opp.who.id == f"agent:{file_hash(chosen)}@{late}ms"
        assert f"sees {late} ms late" in opp.note
        assert ("the nearest to the 900 ms asked" in opp.note) == (ms == 900.0)
    shipped, _ = contest_opponent("pendulum", Contest(None, 0.0))  # no delay: the shipped agent
    assert "sees" not in shipped.note
    with pytest.raises(UserError, match="--agent-delay 300"):  # a --policy given is not swapped
        contest_opponent("pendulum", Contest(None, 200.0), str(slow))


def test_the_shipped_agents_reach_350_ms() -> None:
    """The people's range is about 100-350 ms: `--agent-delay 350` plays the shipped agent trained
    under 350 ms at its own delay (before it shipped, the 300 ms one, saying it was the nearest)."""
    from gesture_gym.agents.policy import policies_dir
    from gesture_gym.game.contest import trained_nearest
    from gesture_gym.game.ratings import file_hash

    shipped = policies_dir() / "pendulum-delay350.pt"
    assert trained_nearest("pendulum", 350.0) == shipped and policy_delay(str(shipped)) == 7
    opp, level = contest_opponent("pendulum", Contest(None, 350.0))
    assert level is None and opp.who.id == f"agent:{file_hash(shipped)}@350ms"
    assert "sees 350 ms late" in opp.note and "nearest to" not in opp.note


# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/game/contest.py: the shipped ladder's levels as the screen names them, a delay in ms and the
# fair policies trained under one, and the policy whose critic draws Pendulum's value map. The reference is
# the shipped files' own JSON.


def ladder_json(env: str) -> dict:
    return json.loads((ladder.ladder_dir() / f"{env}.json").read_text())


@pytest.mark.mutant
def test_a_shipped_ladder_level_named_as_its_json_has_it():
    levels = ladder_json("pendulum")["levels"]
    first, top = levels[0], max(lv["level"] for lv in levels)
    assert top == 5
    opp, lv = contest_opponent("pendulum", Contest(level=1))
    assert opp.name == "agent level 1" and lv.policy.name == first["policy"]
    assert opp.note == (f"level 1 of {top}: score {first['score']:.0f}/100, after {first['episode']} "
                        "training episodes")
    gentle, _ = contest_opponent("pendulum-gentle", Contest(level=1))
    assert gentle.note == opp.note + " (trained on pendulum)"
    assert message(contest_opponent, "pendulum", Contest(level=1), "x.pt") == \
        "give --policy or --agent-level, not both"


@pytest.mark.mutant
def test_a_policy_trained_under_a_delay_is_given_the_actions_in_flight():
    base, seen = probe()
    opp = delayed(base, "pendulum", 50.0, 1)
    assert isinstance(opp.act, DelayedActor) and opp.act.augmented and opp.act.steps == 1
    opp.act(OBS)
    np.testing.assert_array_equal(seen[-1], [*OBS, 0.0])  # the neutral torque in flight at the start
    opp.act(2 * OBS)
    np.testing.assert_array_equal(seen[-1], [*OBS, 0.0])  # a step late; the last action was the probe's 0
    plain, seen = probe()
    opp = delayed(plain, "pendulum", 50.0)
    opp.act(OBS)
    assert seen[-1].shape == (3,) and not opp.act.augmented
    reset_agent(lambda o: o)  # an agent without a memory: nothing to forget, no error


@pytest.mark.mutant
def test_a_cleanrl_file_in_a_contest_plays_the_env_named(cleanrl):
    assert policy_delay(str(cleanrl), "pendulum") == 0
    opp, _ = contest_opponent("pendulum-gentle", Contest(), str(cleanrl))
    assert (opp.name, opp.trained_env) == ("CleanRL DDPG agent", "pendulum-gentle")
