"""Tests written for the mutation bench's survivors in gesture_gym/game/contest.py: the shipped ladder's levels
as the screen names them, a delay in ms and the fair policies trained under one, and the policy whose
critic draws Pendulum's value map. The reference is the shipped files' own JSON."""

from __future__ import annotations

import json

import numpy as np
import pytest

from gesture_gym.agents.delay import DelayedActor
from gesture_gym.agents.policy import load_policy, policies_dir, shipped_policy
from gesture_gym.agents.snapshots import load_critic, q_values
from gesture_gym.errors import UserError
from gesture_gym.game import ladder
from gesture_gym.game.contest import (
    Contest,
    contest_opponent,
    delayed,
    fair_opponent,
    policy_delay,
    reset_agent,
    value_model,
    value_source,
)
from gesture_gym.game.ladder import load_ladder
from gesture_gym.game.opponents import Opponent

OBS = np.array([0.3, 0.95, 0.1], np.float32)
FAIR = policies_dir() / "pendulum-fair.pt"  # trained under 1 step (50 ms) of delay
LATE = policies_dir() / "pendulum-delay100.pt"  # under 2 steps


def ladder_json(env: str) -> dict:
    return json.loads((ladder.ladder_dir() / f"{env}.json").read_text())


def message(call, *args, **kwargs) -> str:
    with pytest.raises(UserError) as info:
        call(*args, **kwargs)
    return str(info.value)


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


def probe() -> tuple[Opponent, list[np.ndarray]]:
    seen: list[np.ndarray] = []
    return Opponent("probe", lambda o: seen.append(np.array(o)) or np.zeros(1, np.float32), "a note"), seen


def test_delays_in_whole_steps_named_on_screen():
    base, _ = probe()
    assert delayed(base, "pendulum", 1000.0).note == "a note; sees 1000 ms late"  # 20 steps of 50 ms
    bare = Opponent("bare", base.act)
    assert delayed(bare, "cartpole", 1000.0).note == "sees 1000 ms late"  # 50 steps of 20 ms
    assert message(delayed, base, "cartpole-discrete", 100.0) == \
        "--agent-delay needs a continuous env, not cartpole-discrete"
    assert message(delayed, base, "pendulum", 0.0, 20) == \
        "this policy was trained under 1000 ms of delay: play it with --agent-delay 1000"
    assert message(delayed, base, "pendulum", 100.0, 1) == \
        "this policy was trained under 50 ms of delay: play it with --agent-delay 50"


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


def test_the_fair_policies_as_opponents():
    for path, steps in ((FAIR, 1), (LATE, 2)):
        opp = fair_opponent("pendulum", str(path))
        assert (opp.name, opp.note, opp.trained_env) == (
            "fair agent", f"trained under a delay of {steps} env steps", "pendulum")
        x = np.concatenate([OBS, np.zeros(steps, np.float32)])
        np.testing.assert_array_equal(opp.act(x), load_policy(path).act(x))
        assert policy_delay(str(path)) == steps == policy_delay(str(path), "pendulum")
    assert fair_opponent("pendulum-gentle", str(FAIR)).name == "fair agent"  # same Gymnasium env
    assert message(fair_opponent, "cartpole", str(FAIR)) == \
        f"{FAIR} was trained on pendulum: play it with --env pendulum"
    assert policy_delay(str(shipped_policy("pendulum"))) == 0


def test_the_contests_agent_by_policy_and_delay():
    shipped = load_policy(shipped_policy("pendulum"))
    opp, level = contest_opponent("pendulum", Contest())
    assert level is None and (opp.name, opp.note) == ("DDPG agent", "trained on pendulum")
    np.testing.assert_array_equal(opp.act(OBS), shipped.act(OBS))
    late, _ = contest_opponent("pendulum", Contest(delay_ms=100.0))
    assert late.note == "trained on pendulum; sees 100 ms late"
    assert isinstance(late.act, DelayedActor) and late.act.steps == 2 and not late.act.augmented
    given, _ = contest_opponent("pendulum-gentle", Contest(), str(shipped_policy("pendulum")))
    assert given.name == "DDPG agent" and given.note.endswith("off its training conditions on pendulum-gentle")
    fair, _ = contest_opponent("pendulum", Contest(delay_ms=50.0), str(FAIR))
    assert (fair.name, fair.note) == ("fair agent", "trained under a delay of 1 env steps; sees 50 ms late")
    assert fair.act.augmented and fair.act.steps == 1
    np.testing.assert_array_equal(fair.act(OBS), load_policy(FAIR).act(np.append(OBS, 0.0)))
    assert message(contest_opponent, "pendulum", Contest(), str(LATE)) == \
        "this policy was trained under 100 ms of delay: play it with --agent-delay 100"


def test_a_cleanrl_file_in_a_contest_plays_the_env_named(cleanrl):
    assert policy_delay(str(cleanrl), "pendulum") == 0
    opp, _ = contest_opponent("pendulum-gentle", Contest(), str(cleanrl))
    assert (opp.name, opp.trained_env) == ("CleanRL DDPG agent", "pendulum-gentle")


def test_the_value_maps_policy_is_the_levels_the_agents_or_the_master():
    levels = load_ladder("pendulum")
    master = ladder.ladder_dir() / ladder_json("pendulum")["levels"][-1]["policy"]
    shipped = shipped_policy("pendulum")
    assert master == levels[-1].policy != shipped
    assert value_source("pendulum", None) == shipped  # the agent a game plays by default
    assert value_source("pendulum-gentle", None) == shipped  # Pendulum's presets play it too
    assert value_source("pendulum", levels[1]) == levels[1].policy
    assert value_source("pendulum", levels[1], str(levels[2].policy)) == levels[1].policy
    assert value_source("pendulum", None, str(levels[2].policy)) == levels[2].policy
    assert value_source("pendulum", None, str(FAIR)) == master  # it has no critic
    assert value_source("cartpole", levels[1]) is None and value_source("cstr", None) is None


def test_the_shipped_pendulum_critic_is_its_runs():
    # the ladder's run is the shipped command remade with --with-critic, the same to the bit; the
    # master is that run polished (the actor only), so the two critics are one
    shipped = load_policy(shipped_policy("pendulum"))
    act, critic = value_model(shipped_policy("pendulum"))
    top_act, top_critic = value_model(load_ladder("pendulum")[-1].policy)
    obs = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 2.0], [-1.0, 0.0, -3.0]], np.float32)
    np.testing.assert_array_equal(act(obs), shipped.act(obs))
    assert not np.array_equal(top_act(obs), act(obs))
    x = np.concatenate([obs, act(obs)], axis=1)
    np.testing.assert_array_equal(critic(x), top_critic(x))


def test_without_a_ladder_an_agent_without_a_critic_has_no_value_map(tmp_path, monkeypatch):
    monkeypatch.setattr(ladder, "ladder_dir", lambda: tmp_path)
    assert value_source("pendulum", None, str(FAIR)) is None
    assert value_source("pendulum", None) == shipped_policy("pendulum")


def test_the_value_model_is_that_policys_actor_and_critic():
    levels = load_ladder("pendulum")
    act, critic = value_model(levels[2].policy)
    policy = load_policy(levels[2].policy)
    obs = np.stack([OBS, -OBS])
    np.testing.assert_array_equal(act(obs), policy.act(obs))
    own = load_critic(levels[2].policy, policy.manifest)
    other = load_critic(levels[0].policy, load_policy(levels[0].policy).manifest)
    q = q_values(critic, obs, act(obs))
    np.testing.assert_array_equal(q, q_values(own, obs, act(obs)))
    assert not np.allclose(q, q_values(other, obs, act(obs)))
