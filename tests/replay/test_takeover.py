"""'What would it do?' (#28): replay --takeover S plays the hand until S, then the agent from that exact
state; results.json holds both futures and DIR/takeover.png draws them."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pygame
import pytest

from gesture_gym.cli import main
from gesture_gym.game.opponents import load_opponent
from gesture_gym.vision import landmarks

ASSETS = Path(__file__).resolve().parents[2] / "assets"


@pytest.fixture(scope="module")
def marks(tmp_path_factory) -> Path:
    """The demo clip's landmarks (tracked once; replays of them run no MediaPipe)."""
    return landmarks.track_file(ASSETS / "demo_open_close.mp4").save(tmp_path_factory.mktemp("tk") / "demo.npz")


def test_the_agent_takes_over_from_the_hands_exact_state(marks, tmp_path, capsys, monkeypatch):
    minari = pytest.importorskip("minari")
    monkeypatch.setenv("GESTURE_GYM_DATA", str(tmp_path / "data"))
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path / "data" / "datasets"))
    plain, took = tmp_path / "plain", tmp_path / "took"
    assert main(["replay", str(marks), "--no-video", "--out", str(plain), "--dataset", "d"]) == 0
    assert main(["replay", str(marks), "--no-video", "--out", str(took), "--takeover", "4"]) == 0
    a = json.loads((plain / "results.json").read_text())
    b = json.loads((took / "results.json").read_text())
    entry = b.pop("takeover")
    assert a == b  # the hand's own replay is untouched
    k0 = entry["step"]
    assert (k0, entry["t"], entry["same_state"]) == (80, 4.0, True)  # Pendulum: dt 0.05 s
    rest = a["steps"][k0:]
    assert entry["hand"]["steps"] == len(rest) == len(entry["agent_future"]["steps"])
    assert entry["hand"]["return"] == pytest.approx(sum(s["reward"] for s in rest), abs=1e-4)
    agent_steps = entry["agent_future"]["steps"]
    assert [s["t"] for s in agent_steps] == [s["t"] for s in rest]
    assert entry["agent_future"]["return"] == pytest.approx(sum(s["reward"] for s in agent_steps), abs=1e-4)
    # the state at the takeover, read from the dataset at full precision: the agent's first action is its own
    obs = np.concatenate([e.observations[:-1] for e in minari.load_dataset("d-v0")])
    first = load_opponent("pendulum").act(obs[k0])
    assert agent_steps[0]["action"] == [round(float(x), 6) for x in np.atleast_1d(first)]
    assert entry["agent"] == "DDPG agent" and entry["agent_future"]["return"] != entry["hand"]["return"]
    picture = pygame.image.load(str(took / entry["picture"]))
    assert picture.get_size() == (1200, 800)
    rgb = pygame.surfarray.array3d(picture).reshape(-1, 3).astype(int)
    from gesture_gym.ui import theme

    for colour in (theme.HUMAN, theme.AGENT):  # both futures are drawn
        assert (np.abs(rgb - np.array(colour)).sum(axis=1) < 30).sum() > 500


def test_a_takeover_outside_the_clip_or_an_agent_without_one_is_one_line(marks, tmp_path, capsys):
    def one_line(argv, *words):
        assert main(argv) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1, err
        assert all(w in err[0] for w in words), err[0]

    out = tmp_path / "o"
    one_line(["replay", str(marks), "--out", str(out), "--takeover", "99"], "--takeover 99", "lasts")
    one_line(["replay", str(marks), "--out", str(out), "--agent", "x.pt"], "--agent", "--takeover")
    one_line(["replay", str(marks), "--out", str(out), "--takeover", "2", "--agent", "nope.pt"], "nope.pt")
    assert not (out / "results.json").exists()


def test_replay_mp4_draws_the_agents_future_beside_the_hand_from_s_on(marks, tmp_path, monkeypatch):
    import cv2

    from gesture_gym.replay import run

    made = []
    real = run._ghost
    monkeypatch.setattr(run, "_ghost", lambda *a: made.append(real(*a)) or made[-1])  # the real one, kept
    plain, took = tmp_path / "plain", tmp_path / "took"
    assert main(["replay", str(marks), "--out", str(plain), "--seed", "3"]) == 0
    assert made == [None]  # no takeover: nothing more is drawn
    assert main(["replay", str(marks), "--out", str(took), "--seed", "3", "--takeover", "4"]) == 0
    ghost, entry = made[1], json.loads((took / "results.json").read_text())["takeover"]
    # the agent drawn is the agent of results.json: the same steps and return from the same state
    assert (ghost.k0, ghost.steps) == (entry["step"], len(entry["agent_future"]["steps"]))
    assert ghost.ret == pytest.approx(entry["agent_future"]["return"], abs=1e-4)

    def frame(folder: Path, i: int) -> np.ndarray:
        cap = cv2.VideoCapture(str(folder / "replay.mp4"))
        cap.set(cv2.CAP_PROP_POS_FRAMES, i)
        ok, bgr = cap.read()
        cap.release()
        assert ok
        return bgr[:, :, ::-1].astype(int)

    from gesture_gym.ui import theme

    def agent_pixels(rgb: np.ndarray) -> int:  # the agent's caption, in the env panel's right half
        panel = rgb[30:80, 700:960].reshape(-1, 3)
        return int((np.abs(panel - np.array(theme.AGENT)).sum(axis=1) < 60).sum())

    fps = 443 / 15.0
    before, after = int(3.0 * fps), int(8.0 * fps)
    assert np.abs(frame(plain, before) - frame(took, before)).mean() < 1.0  # before S: the hand alone
    assert agent_pixels(frame(plain, after)) == 0 and agent_pixels(frame(took, after)) > 30
    env_half = (slice(60, 300), slice(720, 950))  # where the agent's pendulum is drawn from S on
    assert np.abs(frame(plain, after)[env_half] - frame(took, after)[env_half]).mean() > 5
