"""Re-shoot the game's screenshots (docs/screens/*.png) in a real window under Xvfb.

    xvfb-run -a -s "-screen 0 1920x1080x24" .venv/bin/python docs/screens/shoot.py [--size 1920x1080] [NAME ...]

At 1280x720 (the default) each picture is docs/screens/NAME.png; with --size WxH it is
docs/screens/WxH/NAME.png (the same scene, the window at that size).

Each picture is `gesture-gym play` on ../shared/media/one_hand_open_close.mp4 (the one clip whose
licence lets it ship) on the clip's own clock, with scripted keys, saved with --screenshot when it
quits. `stalled` runs on the wall clock and holds the clip's frames back for 2.5 s to show the
camera-stopped banner; `solo_keys` and `next_student` have no camera at all (the keys play).
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
CLIP = REPO.parent / "shared" / "media" / "one_hand_open_close.mp4"

CAM = ["--video", str(CLIP), "--clock", "video"]  # every frame tracked: the same picture on a busy machine
COUNTDOWN = ["--countdown", "2.99"]  # the video clock skips the default countdown; this shows "3"
SHOTS: dict[str, list[str]] = {
    "versus": [*CAM, "--mode", "versus", "--seconds", "6"],
    "versus_1080": [*CAM, "--mode", "versus", "--size", "1920x1080", "--seconds", "6"],
    "turns": [*CAM, "--mode", "turns", "--rounds", "2", "--round-seconds", "6", "--seconds", "10.5"],
    "disturb": [*CAM, "--mode", "disturb", "--seconds", "6"],
    "assist": [*CAM, "--mode", "assist", "--seconds", "6"],
    "results": [*CAM, "--mode", "versus", "--rounds", "1", "--round-seconds", "4", "--press", "type:Ada@7.5",
                "--seconds", "8"],
    "scoreboard": [*CAM, "--mode", "versus", "--rounds", "1", "--round-seconds", "4",
                   "--press", "type:Ada@7.5", "--press", "enter@8", "--seconds", "8.5"],
    "training": [*CAM, "--mode", "versus", "--press", "t@1", "--seconds", "8"],  # while it learns
    "two_players": [*CAM, "--mode", "versus", "--players", "2", "--env", "cartpole-gentle", "--slowmo", "0.5",
                    "--seconds", "5"],
    "help": [*CAM, "--press", "h@4", "--seconds", "5"],
    "debug": ["--video", str(CLIP), "--press", "f3@1", "--seconds", "7"],  # live figures: the wall clock
    # the wall clock: a camera that stops is a wall-clock matter
    "stalled": ["--video", str(CLIP), "--mode", "versus", "--seconds", "7.5"],
    "solo_keys": ["--camera-none", "--mode", "solo", "--env", "cartpole-gentle", "--slowmo", "0.5",
                  "--seconds", "7"],
    "countdown": [*CAM, *COUNTDOWN, "--mode", "versus", "--seconds", "1.2"],
    "watch": [*CAM, "--mode", "watch", "--seconds", "4"],
    "calibrate": [*CAM, "--mode", "versus", "--press", "c@3", "--seconds", "4.5"],
    "paused": [*CAM, "--mode", "versus", "--press", "space@4", "--seconds", "5"],
    # a round's banner: under its own round, its lanes DONE
    "round_over": [*CAM, "--mode", "versus", "--rounds", "2", "--round-seconds", "3", "--seconds", "4.5"],
    # --mode league with no --policy: the env's ladder, levels 1-5, and the hand
    "league": [*CAM, "--mode", "league", "--seconds", "5"],
    # the reaction check (#27) at its first cue
    "reaction": [*CAM, "--reaction", "--name", "Ada", "--seconds", "2.8"],
    # V: the value map under the camera picture, the hand still in sight
    "value": [*CAM, "--mode", "versus", "--press", "v@3", "--seconds", "5"],
    # P on the results: the round's pictures, one at a time at the screen's size
    "pictures": [*CAM, "--mode", "versus", "--rounds", "1", "--round-seconds", "4", "--press", "p@7.5",
                 "--seconds", "8"],
    # N after each match: three students (Ada and Bo on Pendulum, Cy on CartPole), then the fourth's name
    "next_student": ["--camera-none", "--mode", "versus", "--rounds", "1", "--round-seconds", "3",
                     "--countdown", "0", "--press", "right@0.2-1.0", "--press", "type:Ada@7",
                     "--press", "enter@7.3", "--press", "n@8",
                     "--press", "type:Bo@8.5", "--press", "enter@8.8", "--press", "right@9-9.6",
                     "--press", "enter@15.5", "--press", "tab@16", "--press", "right@16.2-16.8",
                     "--press", "type:Cy@23", "--press", "enter@23.3", "--press", "n@24",
                     "--press", "type:Dil@24.5", "--seconds", "25"],
    "hvac_versus": [*CAM, "--env", "hvac", "--mode", "versus", "--seconds", "8"],
    "lunarlander_hand": [*CAM, "--env", "lunarlander", "--mode", "versus", "--seconds", "6"],
}


def shoot(name: str, board: Path, size: str = "1280x720") -> None:
    args = SHOTS[name]
    out = HERE / f"{name}.png"
    if size != "1280x720" and "--size" not in args:
        out = HERE / size / f"{name}.png"
        out.parent.mkdir(exist_ok=True)
        args = [*args, "--size", size]
    no_camera = "--camera-none" in args
    args = [a for a in args if a != "--camera-none"]
    base = ["play", *args, "--screenshot", str(out), "--scoreboard", str(board / f"{name}.sqlite3")]
    if name == "scoreboard":
        _earlier_players(board / f"{name}.sqlite3")
    env = {**os.environ, "GESTURE_GYM_DATA": str(board / "data")}  # nothing kept in the user's folder
    if no_camera or name == "stalled":
        code = _in_process(name, base, no_camera, env)
    else:
        code = subprocess.call([sys.executable, "-m", "gesture_gym", *base], cwd=REPO, env=env)
    print(f"{name}: {'ok' if code == 0 else f'exit {code}'} -> {out.relative_to(REPO)}")


def _earlier_players(path: Path) -> None:
    """A class's earlier rows on the board, so the new one shows among them."""
    from gesture_gym.game.scoreboard import Entry, Scoreboard

    board = Scoreboard(path)
    board.add_many([Entry(who, "pendulum", "versus", 1, 0, 1.0, ret, score, 0.0, "lost")
                    for who, ret, score in (("Eve", -397, 20), ("Di", -399, 20), ("Bo", -429, 13),
                                            ("Cy", -491, -2))])
    board.close()


def _in_process(name: str, argv: list[str], no_camera: bool, env: dict[str, str]) -> int:
    """The two shots a plain command line cannot give: no camera at all, and a camera that stops."""
    code = f"""
import sys, time
from gesture_gym.play import driver
from gesture_gym.vision.frames import VideoSource
from gesture_gym.errors import UserError
if {no_camera!r}:
    def _none(opts):
        return None, "camera 0 did not open: no camera found"
    driver._open_source = _none
else:
    class Stalling(VideoSource):
        def __iter__(self):
            for frame in super().__iter__():
                if frame.index == 150:
                    time.sleep(2.5)  # the camera goes quiet
                yield frame
    driver._open_source = lambda opts: (Stalling({str(CLIP)!r}, mirror=True), "")
from gesture_gym.cli import main
sys.exit(main({argv!r}))
"""
    return subprocess.call([sys.executable, "-c", code], cwd=REPO, env=env)


def main() -> int:
    if not CLIP.is_file():
        sys.stderr.write(f"needs ../shared/media/{CLIP.name} next to the repository\n")
        return 2
    if not os.environ.get("DISPLAY"):
        sys.stderr.write("run under Xvfb: xvfb-run -a -s \"-screen 0 1920x1080x24\" python "
                         "docs/screens/shoot.py\n")
        return 2
    argv = sys.argv[1:]
    size = "1280x720"
    if argv[:1] == ["--size"] and len(argv) > 1:
        size, argv = argv[1], argv[2:]
    names = argv or list(SHOTS)
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            shoot(name, Path(tmp), size)
            time.sleep(0.2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
