"""`gesture-gym demo`: the shipped demo clip steers Pendulum headless; results, video and a summary."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from gesture_gym.commands.checks import SEED
from gesture_gym.errors import UserError

SUMMARY_TIMES = (1.5, 5.0, 9.0, 13.0)  # seconds into the clip of the summary's pictures


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "demo", help="replay the shipped demo clip against Pendulum, headless; results, video, summary",
        description="Run the shipped Apache-2.0 demo clip (a hand opening and closing) through the "
        "hand pipeline against Pendulum-v1 with no window and no network. Writes DIR/results.json, "
        "DIR/replay.mp4 and DIR/summary.png (one page: pictures, the hand's torque, the score, and "
        "the shipped agent from the same start).",
    )
    p.add_argument("--out", default="out/demo", help="output folder (default out/demo)")
    p.add_argument("--seed", type=SEED, default=0, help="seed of the first episode (default 0)")
    p.add_argument("--model", default=None, help="hand_landmarker.task to use (default: see `model`)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    os.environ["SDL_VIDEODRIVER"] = "dummy"  # headless even where a display exists
    from gesture_gym.replay import ReplayOptions, run_replay
    from gesture_gym.resources import demo_clip

    clip = demo_clip()
    out = Path(args.out)
    r = run_replay(ReplayOptions(video=str(clip), env="pendulum", seed=args.seed, out=str(out),
                                 model=args.model))
    agent = agent_return(args.seed)
    write_summary(out, r, agent)
    where = out.resolve()
    sys.stdout.write(
        f"demo: {r['frames']} frames of {clip.name} ({r['frames_with_hand']} with a hand) steered "
        f"{r['env']} for {len(r['steps'])} steps: your return {r['episode_return']:.1f}, the agent's "
        f"{agent:.1f} from the same start\n"
        f"wrote {where / 'results.json'}\n      {where / 'replay.mp4'}\n      {where / 'summary.png'}\n"
    )
    return 0


def agent_return(seed: int) -> float:
    """The shipped Pendulum agent's return over one episode from reset(seed=seed)."""
    from gesture_gym.agents.evaluate import evaluate
    from gesture_gym.agents.policy import load_policy, shipped_policy

    policy = load_policy(shipped_policy("pendulum"))
    return float(evaluate(policy.act, policy.make_env, 1, seed).mean)


def video_frames(path: Path, fps: float, times: tuple[float, ...]) -> list:
    """RGB pictures of `path` at `times` (seconds), as many as it has."""
    import cv2

    cap = cv2.VideoCapture(str(path))
    frames = []
    try:
        for t in times:
            cap.set(cv2.CAP_PROP_POS_FRAMES, round(t * fps))
            ok, bgr = cap.read()
            if ok:
                frames.append(cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB))
    finally:
        cap.release()
    return frames


def write_summary(out: Path, r: dict, agent: float) -> Path:
    """out/summary.png from the replay's results and video."""
    from gesture_gym.game.families.pendulum import pendulum_score
    from gesture_gym.ui import theme
    from gesture_gym.ui.summary import Series, SummaryView, save_summary

    steps = r["steps"]
    first = [s for s in steps if s["episode"] == 0]
    frames = video_frames(out / "replay.mp4", r["fps"], SUMMARY_TIMES)
    if not frames:
        raise UserError(f"cannot read back {out / 'replay.mp4'}: check the OpenCV install")
    t = [s["t"] for s in steps]
    view = SummaryView(
        title="gesture-gym demo: a recorded hand steers Pendulum-v1",
        subtitle=f"{Path(r['video']).name}: {r['frames']} frames at {r['fps']:.2f} fps, "
                 f"{r['mapping']} mapping, mirrored selfie view; g = 9.81, seed {r['seed']}",
        frames=frames,
        frame_times=SUMMARY_TIMES[:len(frames)],
        plots=[("hand's torque, N·m", (-2.0, 2.0),
                [Series(t, [s["action"][0] for s in steps], "hand", theme.HUMAN)]),
               ("reward a step", (-16.3, 0.0),
                [Series(t, [s["reward"] for s in steps], "hand", theme.HUMAN)])],
        figures=[
            ("Frames with a hand", f"{r['frames_with_hand']} / {r['frames']}"),
            ("Env steps", f"{len(steps)} ({len(r['episodes'])} episodes)"),
            ("Return, first episode", f"{r['episode_return']:.1f}"),
            ("Score (0-100)", f"{pendulum_score(r['episode_return'], len(first)):.0f}"),
            ("Agent, same start", f"{agent:.1f}"),
            ("Agent score", f"{pendulum_score(agent, 200):.0f}"),
            ("Doing nothing", "about -1210"),
        ],
        footer=[f"gesture-gym demo --seed {r['seed']}: results.json (every step), replay.mp4 (what "
                "the class saw), this page", "The clip: Apache-2.0 (assets/README.md)."],
    )
    path = out / "summary.png"
    save_summary(path, view)
    return path
