"""Headless replay: a recorded clip drives an env through the live pipeline; writes results and video.

source -> tracker -> mapper -> session (arena at its physical rate, on the video's clock) -> recorder.
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from gesture_gym import atomic, envs
from gesture_gym.errors import UserError
from gesture_gym.game.controllers import HandController
from gesture_gym.game.match import Turn, solo_turn
from gesture_gym.game.options import HandOptions
from gesture_gym.game.plans import HUMANS
from gesture_gym.outputs import check_output
from gesture_gym.progress import Progress
from gesture_gym.replay.inputs import open_input
from gesture_gym.replay.recorder import VideoRecorder, solo_frame
from gesture_gym.ui.panels import no_picture
from gesture_gym.vision.landmarks import LandmarksLog

PLAYER = HUMANS[0]


@dataclass(frozen=True)
class ReplayOptions:
    video: str
    env: str = "pendulum"
    hand: HandOptions = field(default_factory=HandOptions)  # mapping, mapper, seconds to calibrate
    seed: int = 0
    out: str = "out/replay"
    mirror: bool = True
    model: str | None = None
    write_video: bool = True
    allow_partial: bool = False  # a damaged or cut clip: exit 0 all the same (results say partial)
    keep_landmarks: str | None = None  # also write the tracked landmarks here (.npz)
    dataset: str | None = None  # append the hand's episodes to this Minari dataset (gesture_gym.datasets)
    player: str = ""  # the player's name in the dataset (default: the clip's name)
    takeover: float | None = None  # seconds: from then on an agent plays too, from the hand's state
    takeover_policy: str | None = None  # that agent (default: the env's shipped one); a clone's name too
    progress: bool | None = None  # None: when stderr is a terminal
    landmarks_only: bool = False  # replay.mp4 draws no camera picture (the skeleton on black)


def check_out_dir(out: Path) -> None:
    """Create `out` if needed and make sure we can write there, or say what to do."""
    try:
        out.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=out, prefix=".probe.")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise UserError(f"cannot write to {out} ({exc.strerror}): choose another --out DIR") from None


def run_replay(opts: ReplayOptions) -> dict[str, Any]:
    """Replay `opts.video`; write results.json (and replay.mp4) into `opts.out`; return the results."""
    os.environ.setdefault("SDL_VIDEODRIVER", "dummy")  # no window, no display needed
    os.environ.setdefault("SDL_AUDIODRIVER", "dummy")  # envs call pygame.init(): no sound device
    spec = envs.get_spec(opts.env)
    out = Path(opts.out)
    _check_outputs(opts, spec, out)
    agent = _takeover_agent(opts, spec)
    clip = _open_clip(opts)
    turn = solo_turn(spec.name, opts.seed)  # the game's own stepping: a replay is what a class saw
    arena = turn.lanes[0].arena
    controller = HandController(spec, arena.env.action_space, opts.hand.mapping, opts.hand.mapper,
                                aspect=clip.width / clip.height)
    if opts.hand.calibrate is not None:
        controller.start_calibration(opts.hand.calibrate)
    kept = LandmarksLog(clip.fps, clip.width, clip.height, opts.mirror, Path(opts.video).name,
                        clip.frame_count) if opts.keep_landmarks else None
    recorder = VideoRecorder(out / "replay.mp4", clip.fps) if opts.write_video else None
    ghost = _ghost(opts, spec, agent) if recorder is not None else None
    frames, frames_with_hand = _replay_frames(opts, spec, clip, turn, controller, kept, recorder, ghost)
    results = _results(opts, spec, clip.fps, turn, controller, frames, frames_with_hand)
    if clip.partial:
        results["partial"] = {"frames_read": clip.frames_read, "frame_count": clip.frame_count}
    if agent is not None:
        results["takeover"] = _takeover(opts, spec, turn.lanes[0], agent, out)
    if kept is not None:
        kept.frames_read = clip.frames_read if clip.partial else None
        kept.save(opts.keep_landmarks)
    atomic.write_json(out / "results.json", results)
    if not opts.write_video:
        (out / "replay.mp4").unlink(missing_ok=True)  # an older run's video would not match these results
    _save_dataset(opts, spec, clip, turn, controller)
    if clip.partial:
        if not opts.allow_partial:
            raise UserError(f"{clip.damage_line()}: {out / 'results.json'} is marked partial; "
                            "pass --allow-partial to accept it")
        sys.stderr.write(f"gesture-gym replay: warning: {clip.damage_line()}\n")
    return results


def _check_outputs(opts: ReplayOptions, spec: envs.EnvSpec, out: Path) -> None:
    """Refuse, before the replay, an output over an input, an unwritable --out, a wrong dataset."""
    for name in ("results.json", "replay.mp4"):  # the clip, a FIFO or a device under either name
        check_output(out / name, "--out", [opts.video, opts.model], folder_made=True)
    check_output(opts.keep_landmarks, "--keep-landmarks", [opts.video, opts.model, out / "results.json"],
                 folder_made=opts.keep_landmarks is not None and Path(opts.keep_landmarks).parent == out)
    check_out_dir(out)
    if opts.dataset is not None:
        from gesture_gym.datasets.store import check_dataset

        check_dataset(opts.dataset, spec.name)


def _takeover_agent(opts: ReplayOptions, spec: envs.EnvSpec):
    """The agent for --takeover (a bad file: one line before the replay), or None."""
    agent = None
    if opts.takeover is not None:
        from gesture_gym.game.opponents import load_opponent

        agent = load_opponent(spec.name, opts.takeover_policy)  # a bad file: one line before the replay
    return agent


def _open_clip(opts: ReplayOptions):
    """Open the clip; refuse a --takeover time past its end."""
    clip = open_input(opts)
    if opts.takeover is not None and clip.frame_count and opts.takeover >= clip.frame_count / clip.fps:
        clip.__exit__(None, None, None)
        raise UserError(f"--takeover {opts.takeover:g}: the clip lasts {clip.frame_count / clip.fps:.2f} s; "
                        "choose a time inside it")
    return clip


def _ghost(opts: ReplayOptions, spec: envs.EnvSpec, agent):
    """replay.mp4's picture of the takeover agent's future (None without --takeover)."""
    if agent is None:
        return None
    from gesture_gym.replay.takeover import Ghost

    return Ghost(spec.name, opts.seed, float(opts.takeover), agent.act, agent.name)


def _replay_frames(opts: ReplayOptions, spec: envs.EnvSpec, clip, turn: Turn, controller: HandController,
                   kept: LandmarksLog | None, recorder: VideoRecorder | None, ghost=None) -> tuple[int, int]:
    """Drive the turn with the clip's hand, frame by frame; return (frames, frames with a hand)."""
    arena = turn.lanes[0].arena
    frames = frames_with_hand = 0
    env_rgb, env_version = None, -1
    ok = False
    bar = Progress(clip.frame_count, "replay", enabled=opts.progress)
    try:
        # closed before the tracker is: a worker still inside MediaPipe when Ctrl-C tears the
        # tracker down aborts the process (SIGABRT) instead of exiting 130
        with clip, contextlib.closing(clip.pairs(overlap=recorder is not None)) as pairs:
            for rgb, hf in pairs:
                hand = hf.hands[0].landmarks if hf.hands else None
                decision = controller.decide(hf.t, hand)
                turn.observe(hf.t, PLAYER, decision)
                frames += 1
                frames_with_hand += hand is not None
                if kept is not None:
                    kept.add(hf)
                if recorder is not None:
                    if arena.version != env_version:
                        env_rgb, env_version = arena.render(), arena.version
                    if ghost is not None:
                        ghost.follow(turn.lanes[0])
                    picture = no_picture(rgb) if opts.landmarks_only else rgb
                    recorder.write(solo_frame(spec, picture, hf, decision, arena, env_rgb, ghost))
                bar.update(1, ret=arena.episode.ret)
        if frames == 0:
            raise UserError(f"{opts.video} has no frames that decode: check the file, or record a new clip")
        ok = True
    finally:
        bar.close()
        arena.close()
        if ghost is not None:
            ghost.close()
        if recorder is not None:
            recorder.finish(ok)
    return frames, frames_with_hand


def _save_dataset(opts: ReplayOptions, spec: envs.EnvSpec, clip, turn: Turn,
                  controller: HandController) -> None:
    """Append the hand's episodes to --dataset (not for a partial clip unless --allow-partial)."""
    if opts.dataset is not None and not (clip.partial and not opts.allow_partial):
        from gesture_gym.datasets import Played, save_lane

        name = Path(opts.video).name
        played = Played(opts.player or Path(opts.video).stem, controller.mapping, "replay", name)
        added = save_lane(opts.dataset, spec.name, turn.lanes[0], played)
        sys.stderr.write(f"gesture-gym replay: {added} episode{'s' if added != 1 else ''} added to dataset "
                         f"{opts.dataset!r}\n")


def _takeover(opts: ReplayOptions, spec: envs.EnvSpec, lane, agent, out: Path) -> dict[str, Any]:
    """Both futures from --takeover S, and their picture (DIR/takeover.png) where the env has a plot."""
    from gesture_gym.game.trajectory import family_of, plot_data
    from gesture_gym.replay.takeover import takeover

    entry, tracks = takeover(spec.name, opts.seed, lane, float(opts.takeover), agent.act, agent.name)
    if family_of(spec.name) is not None:
        from gesture_gym.ui.round_plots import save_round_pictures

        title = f"the hand until {entry['t']:g} s, then the hand (recorded) beside {agent.name}"
        paths = save_round_pictures(out / "takeover", plot_data(spec.name, tracks, title))
        entry["picture"] = paths["plot"].name
    return entry


def calibration_dict(calibration) -> dict[str, float] | list[dict[str, float]]:
    """A calibration for results.json: {"neutral", "span"}, or one per axis of a two-axis mapping."""
    if isinstance(calibration, tuple):
        return [calibration_dict(c) for c in calibration]
    return {k: round(v, 6) for k, v in asdict(calibration).items()}


def _results(opts: ReplayOptions, spec: envs.EnvSpec, fps: float, turn: Turn,
             controller: HandController, frames: int, frames_with_hand: int) -> dict[str, Any]:
    lane = turn.lanes[0]
    episodes = [e for e in lane.arena.episodes if e.steps]
    return {
        "video": opts.video,
        "env": spec.name,
        "env_id": spec.env_id,
        "env_kwargs": spec.kwargs,
        "mapping": controller.mapping,
        "calibration": calibration_dict(controller.mapper.calibration),
        "mirror": opts.mirror,
        "seed": opts.seed,
        "fps": round(fps, 6),
        "dt": lane.arena.dt,
        "frames": frames,
        "frames_with_hand": frames_with_hand,
        "episode_return": round(episodes[0].ret, 6) if episodes else 0.0,
        "episodes": [e.as_dict() for e in episodes],
        "steps": [r.as_dict() for r in lane.records],
    }
