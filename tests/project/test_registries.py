"""A new env family, game mode, gesture mapping and agent file format are each one object and one
registry entry: this module adds a toy of each from here alone, then plays a headless match with
all four through the real command (real MediaPipe on a recorded hand, real pygame drawing)."""

from __future__ import annotations

import json
from typing import ClassVar

import gymnasium as gym
import numpy as np
import pytest

from gesture_gym import envs
from gesture_gym.agents import formats
from gesture_gym.agents.external import MLPActor, manifest_for
from gesture_gym.agents.trained import Policy
from gesture_gym.cli import main
from gesture_gym.control import mappings
from gesture_gym.game import families, modes
from gesture_gym.game.families import Family, Figures
from gesture_gym.game.modes import Mode
from gesture_gym.game.plans import AGENT, LanePlan

TOY_ID = "GestureGymToy/Reach-v0"


class Reach(gym.Env):
    """A point on a line that the action pushes; the reward is minus its distance from 0."""

    metadata: ClassVar[dict] = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, render_mode: str | None = None) -> None:
        self.observation_space = gym.spaces.Box(-2.0, 2.0, (1,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float32)
        self.render_mode, self.dt, self.x = render_mode, 0.1, 0.0

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.x = float(self.np_random.uniform(-1.0, 1.0))
        return np.array([self.x], np.float32), {}

    def step(self, action):
        self.x = float(np.clip(self.x + 0.2 * float(np.ravel(action)[0]), -2.0, 2.0))
        return np.array([self.x], np.float32), -abs(self.x), False, False, {}

    def render(self):
        frame = np.full((60, 120, 3), 40, np.uint8)
        frame[:, int((self.x + 2.0) / 4.0 * 119)] = 255
        return frame


class Closeness(Family):
    """The toy family: points are the share of steps within 0.25 of the target."""

    name = "reach"
    goal = "Hold the point on the middle"
    round_seconds = 2.0
    figures = Figures(("Close",), lambda sc: [f"{sum(s.upright_steps for s in sc)}"], "Close",
                      lambda v: f"{v:.0f}", lambda a, n: f"{a.upright_steps / n:.0f} close steps")

    def upright(self, obs):
        return abs(float(obs[0])) <= 0.25

    def points(self, score):
        return float(score.upright_steps)

    def headline(self, score):
        return f"{score.upright_steps}", "close steps"

    def margin(self, a, b):
        return f"by {abs(a.upright_steps - b.upright_steps)} close steps"


class AgentFirst(Mode):
    """The toy mode: the agent shows the way, then each player takes their turn from the same start."""

    name = "agentfirst"
    help = "the agent plays first, then you, from the same start"
    turn_line = "follow the agent"

    def turns(self, people, agents):
        return [(LanePlan((p,)),) for p in (AGENT, *people)]


def pinch(landmarks: np.ndarray, aspect: float) -> float:
    """Thumb tip to index tip over the palm's size: about 0 pinched, 1 or more apart."""
    palm = np.linalg.norm(landmarks[9, :2] - landmarks[0, :2]) + 1e-9
    value = float(np.linalg.norm(landmarks[4, :2] - landmarks[8, :2]) / palm)
    PINCHES.append((landmarks.shape, round(value, 2)))
    return value


PINCHES: list[tuple[tuple[int, ...], float]] = []
# on the open-close clip it reads from 0.27 (closed) to above 1.1 (open): neutral 0.8, full at +/-0.5
PINCH = mappings.Mapping("pinch", pinch, 0.8, 0.5, 0.1, 1.0, 2.0, "Pinch and open your fingers")


def read_toy(path, data: bytes, env_name: str | None) -> Policy:
    """A .toy agent: 'TOY1' then JSON {"w": [...], "b": [...]} of one linear layer, nothing else."""
    import torch

    from gesture_gym.agents.external import env_spaces

    body = json.loads(data[4:].decode())
    spec, obs_dim, low, high = env_spaces(env_name, path, "toy agent")
    layers = [(torch.tensor(body["w"], dtype=torch.float32), torch.tensor(body["b"], dtype=torch.float32))]
    actor = MLPActor(layers, "Identity", True, low, high)
    source = {"kind": "toy", "algo": "linear", "file": path.name}
    return Policy(actor, manifest_for(spec, obs_dim, low, high, actor, source, "Toy", "Identity"), path)


TOY_FORMAT = formats.AgentFormat("toy", (".toy",), ".toy", "a toy file", "toy linear agents (.toy)",
                                 read_toy, magic=b"TOY1", container="a toy agent")


@pytest.fixture
def toys(monkeypatch):
    """The four toys registered for one test (the registries are left as they were after it)."""
    if TOY_ID not in gym.registry:
        gym.register(id=TOY_ID, entry_point=Reach, max_episode_steps=30)
    monkeypatch.setitem(envs.ENVS, "reach", envs.EnvSpec("reach", TOY_ID, {}, "pinch", unit="m"))
    monkeypatch.setitem(families.FAMILIES, "reach", Closeness())
    monkeypatch.setitem(modes.MODES, "agentfirst", AgentFirst())
    monkeypatch.setitem(mappings.MAPPINGS, "pinch", PINCH)
    monkeypatch.setitem(formats.FORMATS, "toy", TOY_FORMAT)
    PINCHES.clear()


def test_each_toy_is_found_through_its_registry(toys, tmp_path):
    assert families.of_env("reach").name == "reach" and envs.spaces("reach").dt == 0.1
    plans = modes.plan_turns("agentfirst", 2, seed=4)
    assert [(p.round, p.turn, p.seed, p.players) for p in plans] == [
        (1, 1, 4, (AGENT,)), (1, 2, 4, ("p1",)), (2, 1, 104, (AGENT,)), (2, 2, 104, ("p1",))]
    assert mappings.tip("pinch") == "Pinch and open your fingers"
    assert ".toy" in formats.suffixes() and "toy linear agents (.toy)" in formats.supported()
    bad = tmp_path / "bad.toy"
    bad.write_bytes(b"not a toy")
    from gesture_gym.agents.policy import load_policy
    from gesture_gym.errors import UserError

    with pytest.raises(UserError, match="is not a toy agent: gesture-gym reads"):
        load_policy(bad, "reach")


def test_a_headless_match_plays_the_toy_env_mode_mapping_and_agent(toys, tmp_path, demo_clip, model_path):
    agent = tmp_path / "follower.toy"
    agent.write_bytes(b"TOY1" + json.dumps({"w": [[-3.0]], "b": [0.0]}).encode())
    out = tmp_path / "play.json"
    argv = ["play", "--headless", "--video", str(demo_clip), "--env", "reach", "--mode", "agentfirst",
            "--mapping", "pinch", "--policy", str(agent), "--rounds", "1", "--seed", "2",
            "--results", str(out), "--scoreboard", str(tmp_path / "s.sqlite3"), "--model", str(model_path)]
    assert main(argv) == 0
    report = json.loads(out.read_text())
    assert (report["env"], report["mode"], report["agent"]) == (
        "reach", "agentfirst", {"name": "Toy agent", "note": "from follower.toy"})
    turns = report["turns"]
    assert [[lane["owner"] for lane in t["lanes"]] for t in turns] == [[AGENT], ["p1"]]
    agent_steps, hand_steps = turns[0]["lanes"][0]["steps"], turns[1]["lanes"][0]["steps"]
    assert len(agent_steps) == len(hand_steps) == 20  # the family's 2 s round at the env's 0.1 s
    # the file's agent, tanh(-3 x), pushes the point to the middle and holds it there
    assert all(abs(s["reward"]) < 0.01 for s in agent_steps[10:])
    # the hand drove its turn through the pinch feature, on real landmarks of the recorded hand
    assert PINCHES and {shape for shape, _ in PINCHES} == {(21, 3)} and any(s["hand"] for s in hand_steps)
    assert len({round(s["action"][0], 3) for s in hand_steps if s["hand"]}) > 3
    close = {lane["owner"]: round(lane["score"]["upright_s"] / 0.1) for t in turns for lane in t["lanes"]}
    assert close[AGENT] >= 15  # within 0.25 of the middle (the family's rule) from its 5th step on
    headline = report["outcome"]["headline"]
    if close[AGENT] == close["p1"]:
        assert headline == "A draw"
    else:
        who = "Agent" if close[AGENT] > close["p1"] else "Player 1"
        assert headline == f"{who} wins by {abs(close[AGENT] - close['p1'])} close steps"
