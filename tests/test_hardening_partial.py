"""#30 class 2: a match the clip cuts short is said before it starts, marked partial in the results JSON
and the lesson report, and exits 2 unless --allow-partial; with no --rounds a clip plays the rounds it
fills. Real MediaPipe on the shipped demo clip (cut short here)."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import pytest

from gesture_gym.cli import main
from gesture_gym.game.match import MatchConfig
from gesture_gym.play.fit import fit_to_clip, match_seconds, rounds_filled
from gesture_gym.play.options import GameOptions


@pytest.fixture(scope="module")
def short_clip(demo_clip: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The first 48 frames (1.6 s) of the demo clip as an MJPG AVI (its header counts the frames)."""
    path = tmp_path_factory.mktemp("clip") / "short.avi"
    cap = cv2.VideoCapture(str(demo_clip))
    fps = cap.get(cv2.CAP_PROP_FPS)
    writer = None
    for _ in range(48):
        ok, bgr = cap.read()
        assert ok
        if writer is None:
            h, w = bgr.shape[:2]
            writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), fps, (w, h))
        writer.write(bgr)
    writer.release()
    cap.release()
    return path


@pytest.fixture(autouse=True)
def _model(model_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("GESTURE_GYM_MODEL", str(model_path))


def _opts(rounds: int = 3, fit: bool = False, mode: str = "versus", **kw) -> GameOptions:
    return GameOptions(match=MatchConfig(rounds=rounds, mode=mode, **kw), countdown=0.0, fit_rounds=fit)


def test_match_seconds_counts_turns_banners_and_slow_motion() -> None:
    assert match_seconds(_opts(), 1) == 10.0
    assert match_seconds(_opts(), 2) == 23.0  # a 3 s banner between rounds
    assert match_seconds(_opts(mode="turns"), 1) == 23.0  # two turns a round
    assert match_seconds(_opts(slowmo=0.5), 1) == 20.0
    assert rounds_filled(_opts(), 15.0) == 1 and rounds_filled(_opts(), 36.0) == 3


def test_default_rounds_become_the_rounds_the_clip_fills() -> None:
    opts, said = fit_to_clip(_opts(fit=True), 15.0)
    assert opts.match.rounds == 1 and "fills 1 of the default 3 rounds" in said


def test_rounds_asked_stay_and_the_cut_is_said_first() -> None:
    opts, said = fit_to_clip(_opts(rounds=2), 15.0)
    assert opts.match.rounds == 2 and "round 2 will be cut short" in said
    opts, said = fit_to_clip(_opts(fit=True), 4.0)  # shorter than one round: the one round is cut
    assert opts.match.rounds == 1 and "round 1 will be cut short" in said
    assert fit_to_clip(_opts(rounds=2), 23.0) == (_opts(rounds=2), "")
    assert fit_to_clip(_opts(), None)[1] == ""  # a container that does not say its length


def _play(clip: Path, tmp_path: Path, *argv: str) -> int:
    return main(["play", "--headless", "--video", str(clip), "--results", str(tmp_path / "r.json"),
                 "--scoreboard", str(tmp_path / "s.sqlite3"), *argv])


def test_a_clip_cut_round_is_partial_and_exits_2(short_clip: Path, tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    assert _play(short_clip, tmp_path, "--rounds", "2", "--round-seconds", "1") == 2
    cap = capsys.readouterr()
    assert "round 2 will be cut short" in cap.err and "--allow-partial" in cap.err.splitlines()[-1]
    assert "Traceback" not in cap.err and cap.out.startswith("Cut short after 1 of 2 rounds")
    report = json.loads((tmp_path / "r.json").read_text())
    assert report["partial"] == {"rounds": 2, "rounds_finished": 1, "why": "the clip ended"}
    assert report["outcome"]["headline"].startswith("Cut short")


def test_allow_partial_accepts_it(short_clip: Path, tmp_path: Path) -> None:
    assert _play(short_clip, tmp_path, "--rounds", "2", "--round-seconds", "1", "--allow-partial") == 0
    assert json.loads((tmp_path / "r.json").read_text())["partial"]["rounds_finished"] == 1


def test_a_clip_shorter_than_one_round_is_not_a_finished_match(short_clip: Path, tmp_path: Path,
                                                               capsys: pytest.CaptureFixture[str]) -> None:
    """It printed 'No rounds played' with rc 0: now the cut round is in the results, marked."""
    assert _play(short_clip, tmp_path) == 2
    assert "round 1 will be cut short" in capsys.readouterr().err
    report = json.loads((tmp_path / "r.json").read_text())
    assert [t["finished"] for t in report["turns"]] == [False] and report["partial"]["rounds_finished"] == 0
    assert main(["report", "--results", str(tmp_path / "r.json"), "--out", str(tmp_path / "l.html"),
                 "--scoreboard", str(tmp_path / "s.sqlite3")]) == 0
    assert "1 (cut short)" in (tmp_path / "l.html").read_text()


def test_the_readme_command_plays_the_rounds_the_demo_fills(tmp_path: Path,
                                                            capsys: pytest.CaptureFixture[str]) -> None:
    """`play --headless --video demo` (what `play` does with neither camera nor display): 15 s, 3 x 10 s
    asked by default, so one round, said on stderr, a finished match and rc 0."""
    assert _play(Path("demo"), tmp_path) == 0
    cap = capsys.readouterr()
    assert "fills 1 of the default 3 rounds" in cap.err
    report = json.loads((tmp_path / "r.json").read_text())
    assert report["rounds"] == 1 and "partial" not in report
    assert [t["finished"] for t in report["turns"]] == [True]
    assert not cap.out.startswith("Cut short")


def test_headless_on_a_camera_stream_ends_after_its_round(demo_clip: Path, tmp_path: Path,
                                                          capsys: pytest.CaptureFixture[str]) -> None:
    """#30 item 8: `play --headless --camera URL --rounds 1` never exited; nobody can press Esc there."""
    import time

    from tests.mjpeg import MjpegServer

    with MjpegServer(demo_clip, limit=60) as server:
        t0 = time.monotonic()
        assert main(["play", "--headless", "--camera", server.url, "--rounds", "1", "--round-seconds", "2",
                     "--countdown", "0", "--results", str(tmp_path / "r.json"),
                     "--scoreboard", str(tmp_path / "s.sqlite3")]) == 0
        took = time.monotonic() - t0
    assert "ends after the match" in capsys.readouterr().err and took < 60
    report = json.loads((tmp_path / "r.json").read_text())
    assert [t["finished"] for t in report["turns"]] == [True] and "partial" not in report
