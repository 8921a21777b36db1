"""`gesture-gym play`: the game window. A hand (webcam or clip), the keys or the mouse against the agent."""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

from gesture_gym.agents import formats
from gesture_gym.commands.checks import SECONDS, SEED, camera, check_output_file, integer, number
from gesture_gym.commands.mapper_args import add_mapper_args, hand_options
from gesture_gym.envs import ENVS, get_spec
from gesture_gym.game import modes as game_modes
from gesture_gym.ui.keys import keys_text


class _KeysFormatter(argparse.HelpFormatter):
    """Wrapped description and flags; the key table (the epilog) kept line by line."""

    def _fill_text(self, text: str, width: int, indent: str) -> str:
        if text.startswith("keys in the window"):
            return "".join(indent + line for line in text.splitlines(keepends=True))
        return super()._fill_text(text, width, indent)


def add_parser(sub: argparse._SubParsersAction) -> None:
    modes = game_modes.help_text()
    p = sub.add_parser(
        "play", help="the game window: your hand (or keys/mouse) against the agent",
        description="Open the game window. With no camera the arrow keys and the mouse steer. "
        f"Modes: {modes}.", epilog=f"keys in the window (H shows them too):\n{keys_text()}",
        formatter_class=_KeysFormatter,
    )
    _add_match_args(p)
    _add_agent_args(p)
    _add_input_args(p)
    _add_window_args(p)
    _add_output_args(p)
    add_mapper_args(p)
    p.set_defaults(run=run)


def _add_match_args(p: argparse.ArgumentParser) -> None:
    """The env, the mode, the players and the rules of a match."""
    p.add_argument("--env", default="pendulum", help=f"one of {', '.join(ENVS)} (default pendulum)")
    p.add_argument("--mode", choices=list(game_modes.MODES), default="versus", help="default versus")
    p.add_argument("--players", type=int, choices=(0, 1, 2), default=1,
                   help="2: two hands, the left and right halves of the picture; 0: a league of "
                        "agents alone (default 1)")
    p.add_argument("--rounds", type=integer(1, 100), default=None,
                   help="rounds in a match (default 3; from a clip on its clock, as many of 3 as it fills)")
    p.add_argument("--allow-partial", action="store_true",
                   help="accept a match the clip cuts short: exit 0 (the results say partial); "
                        "default: the same results, exit 2")
    p.add_argument("--round-seconds", type=SECONDS, default=None,
                   help="simulated seconds a round lasts (default: Pendulum 10, CartPole 15)")
    p.add_argument("--slowmo", type=number(0, 10, lo_open=True), default=1.0,
                   help="the simulation runs at this fraction of real time, for everyone (default 1)")
    p.add_argument("--assist-share", type=number(0, 1), default=0.5,
                   help="assist mode: your share of the blended action, 0..1 (default 0.5)")
    p.add_argument("--max-rate", type=number(0, None, lo_open=True), default=None,
                   help="one rate limit for human and agent, in action ranges a second (default none)")


def _add_agent_args(p: argparse.ArgumentParser) -> None:
    """The agent: its policy, its level, its delay, and the reaction check."""
    p.add_argument("--policy", action="append", default=[], metavar="FILE",
                   help=f"the agent: {formats.short_text()} (default: the shipped one for "
                        "the env); --mode league: repeat it, or give a folder (up to six agents; "
                        "default: the env's agent ladder, levels 1-5)")
    p.add_argument("--agent-level", type=int, default=None, metavar="N",
                   help="play the agent ladder's level N (1-5: a beginner's agent to the master; "
                        "L in the window changes it; default: the shipped agent)")
    p.add_argument("--agent-delay", default="0", metavar="MS",
                   help="the agent acts on what it saw MS ms ago, like a hand through a camera; "
                        "'fair': this machine's capture-to-action latency + the camera's; 'me': the "
                        "player's measured reaction (--reaction, kept by --name) (default 0)")
    p.add_argument("--reaction", action="store_true",
                   help="open on the reaction check: cues, the hand's response timed, the median kept "
                        "by --name (K in the window)")


def _add_input_args(p: argparse.ArgumentParser) -> None:
    """Where the hands come from: the camera or a clip, the seed, the names, the picture, the model."""
    src = p.add_mutually_exclusive_group()
    src.add_argument("--camera", type=camera, default=None, metavar="N|URL",
                     help="camera index, or a phone's stream: an MJPEG URL (http://PHONE-IP:8080/video) or "
                     "rtsp://... (default: camera 0 if it opens, else the keys and mouse)")
    src.add_argument("--video", default=None, metavar="FILE",
                     help="a recorded clip instead of a camera; `demo` plays the shipped demo clip")
    p.add_argument("--seed", type=SEED, default=0, help="seed of the first round (default 0)")
    p.add_argument("--name", dest="names", action="append", default=[], metavar="NAME",
                   help="player names (repeat for player 2; default 'Player 1', 'Player 2')")
    p.add_argument("--no-mirror", dest="mirror", action="store_false",
                   help="do not mirror the picture (default: mirrored selfie view)")
    p.add_argument("--model", default=None, help="hand_landmarker.task to use")


def _classroom(given: bool | None) -> bool:
    """--classroom / --no-classroom, else the setting kept in the data folder."""
    from gesture_gym import kept_settings

    return kept_settings.get("classroom") if given is None else given


def _landmarks_only(args: argparse.Namespace) -> bool:
    """--landmarks-only / --no-landmarks-only, else the kept setting; said in one line for a screenshot."""
    from gesture_gym import kept_settings

    private = kept_settings.landmarks_only(args.landmarks_only)
    if private and args.screenshot:
        sys.stderr.write(f"landmarks-only: {args.screenshot} will show no camera picture, the hand's "
                         "skeleton on black (--no-landmarks-only: off this run)\n")
    return private


def _add_window_args(p: argparse.ArgumentParser) -> None:
    """The window: fullscreen, classroom, sound, size, countdown, training, headless and its clock."""
    p.add_argument("--fullscreen", action="store_true", help="start in desktop fullscreen (F11)")
    p.add_argument("--classroom", action=argparse.BooleanOptionalAction, default=None,
                   help="for a projector: larger type, no settings line, the raw return only on the "
                        "results and the report (default: the kept setting, `gesture-gym settings "
                        "classroom on|off`; --no-classroom: off for this run)")
    p.add_argument("--mute", action="store_true", help="start with the sounds off (M turns them on)")
    p.add_argument("--size", default="1280x720", help="window size WxH (default 1280x720)")
    p.add_argument("--countdown", type=number(0, 60), default=3.0,
                   help="seconds of countdown before each round (default 3; 0 on a video's clock)")
    p.add_argument("--train-budget", type=SECONDS, default=60.0, metavar="SECONDS",
                   help="T trains a fresh agent until its env's competence target is met, for at "
                        "most this long (default 60; T again trains on)")
    p.add_argument("--headless", action="store_true",
                   help="no window (SDL dummy driver); with --video it runs on the video's clock")
    p.add_argument("--clock", choices=("auto", "wall", "video"), default="auto",
                   help="auto: the video's clock for --headless --video, else the wall clock")
    p.add_argument("--seconds", type=SECONDS, default=None, help="quit after this many seconds")
    p.add_argument("--screenshot", default=None, metavar="PNG", help="save the last frame on quit")
    p.add_argument("--landmarks-only", action=argparse.BooleanOptionalAction, default=None,
                   help="the screenshot keeps no camera picture, the hand's skeleton on black (default: the "
                        "kept setting, `gesture-gym settings landmarks-only on|off`; --no-landmarks-only: "
                        "off this run)")


def _add_output_args(p: argparse.ArgumentParser) -> None:
    """What is kept (results, landmarks, dataset, scoreboard), gestures and scripted keys."""
    p.add_argument("--results", default=None, metavar="JSON",
                   help="write what happened (per-step actions and rewards, scores, outcome)")
    p.add_argument("--keep-landmarks", default=None, metavar="FILE.npz",
                   help="keep the hands' tracked landmarks and times (no picture, no face) in FILE.npz on "
                        "quitting; `replay FILE.npz` replays that hand")
    p.add_argument("--dataset", default=None, metavar="NAME",
                   help="keep the hands' play (observations, actions, rewards) in the Minari dataset NAME "
                        "in the data folder, each turn as it ends (see `gesture-gym dataset`)")
    p.add_argument("--scoreboard", default=None, metavar="FILE",
                   help="the scoreboard database (default: scoreboard.sqlite3 in the data folder)")
    p.add_argument("--gestures", action=argparse.BooleanOptionalAction, default=None,
                   help="hands-free commands: hold an open palm (start / pause), thumbs up (next / OK), a "
                   "fist (cancel), pointing up (calibrate) for 1 s; during a round only a second hand "
                   "(default: on with a camera, off with --video)")
    p.add_argument("--press", action="append", default=[], metavar="KEY@S",
                   help="scripted keys for demos: h@2 taps H at 2 s, right@1-3 holds Right, type:Ada@9")


SIZE_MOST = (7680, 4320)


def _size(text: str) -> tuple[int, int]:
    from gesture_gym.errors import UserError

    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise UserError(f"--size {text!r}: write WIDTHxHEIGHT, e.g. 1920x1080") from None
    if w < 320 or h < 240:
        raise UserError(f"--size {text!r} is too small: use at least 320x240")
    if w > SIZE_MOST[0] or h > SIZE_MOST[1]:  # 99999x99999 asked SDL for 40 GB of window
        raise UserError(f"--size {text!r} is too big: use at most {SIZE_MOST[0]}x{SIZE_MOST[1]} (8K), "
                        "or --fullscreen for the whole screen")
    return w, h


def run(args: argparse.Namespace) -> int:
    from gesture_gym.game.match import MatchConfig
    from gesture_gym.play.driver import has_display, run_live
    from gesture_gym.play.script import parse_press

    for item in args.press:
        parse_press(item)  # a time that is not finite, or a hold ending first: refused before the window
    delay = _agent_delay(args)
    if args.agent_level is not None:
        from gesture_gym.game.ladder import pick_level

        pick_level(args.env, args.agent_level)  # a wrong level is refused before a window opens

    match = MatchConfig(env=args.env, mode=args.mode, rounds=args.rounds or 3, seed=args.seed,
                        players=args.players,
                        round_seconds=args.round_seconds, slowmo=args.slowmo, assist_share=args.assist_share,
                        max_rate=args.max_rate)
    hand = hand_options(args, args.env)
    policy, league = _agents(args)
    _check_outputs(args, league)
    if league:
        match = replace(match, agents=len(league))
    opts = _live_options(args, match, hand, policy, league, delay)
    if not args.headless and not has_display():
        opts = _no_display(opts, args)
    elif opts.headless and opts.video is None and opts.seconds is None:
        opts = _ends_after_the_match(opts)
    report = run_live(opts)
    _after_match(args, opts, report)
    return 0


def _agent_delay(args: argparse.Namespace) -> float:
    """The agent's delay in ms from --agent-delay (a number, 'fair', or 'me')."""
    from gesture_gym.errors import UserError
    from gesture_gym.game.fair import agent_delay_ms

    if args.agent_delay.strip().lower() == "me":
        from gesture_gym.game.reactions import median_ms
        from gesture_gym.game.scoreboard import clean_name

        return min(2000.0, median_ms(clean_name(args.names[0] if args.names else "", "Player 1")))
    else:
        try:
            return agent_delay_ms(args.agent_delay)
        except ValueError as exc:
            raise UserError(str(exc)) from None


def _check_outputs(args: argparse.Namespace, league: tuple[str, ...]) -> None:
    """Refuse, before the match, output files that would overwrite an input, and a wrong dataset."""
    from gesture_gym.outputs import agent_inputs

    inputs = [_video(args.video), args.model, args.scoreboard, *agent_inputs([*args.policy, *league])]
    check_output_file(args.results, "--results", inputs)  # before the match, not after it
    check_output_file(args.screenshot, "--screenshot", [*inputs, args.results])
    if args.keep_landmarks is not None:
        from gesture_gym.commands.replay import check_landmarks_out

        check_output_file(str(check_landmarks_out(args.keep_landmarks)), "--keep-landmarks",
                          [*inputs, args.results, args.screenshot])
    if args.dataset is not None:
        from gesture_gym.datasets.store import check_dataset

        check_dataset(args.dataset, get_spec(args.env).name)


def _live_options(args: argparse.Namespace, match, hand, policy: str | None, league: tuple[str, ...],
                  delay: float):
    """The window's options (LiveOptions) from the command line."""
    from gesture_gym.cli import LAUNCHED
    from gesture_gym.play.driver import LiveOptions
    from gesture_gym.play.options import GameOptions
    from gesture_gym.vision.stream import camera_spec

    camera = None if args.camera is None else camera_spec(args.camera)
    gestures = args.video is None if args.gestures is None else args.gestures
    game = GameOptions(match=match, hand=hand, policy=policy, league=league, countdown=args.countdown,
                       names=tuple(args.names), train_budget=args.train_budget,
                       agent_level=args.agent_level, agent_delay_ms=delay, results=args.results,
                       gestures=gestures, fit_rounds=args.rounds is None, reaction=args.reaction,
                       dataset=args.dataset, keep_landmarks=args.keep_landmarks, mirror=args.mirror,
                       classroom=_classroom(args.classroom))
    opts = LiveOptions(
        game=game, camera=camera, video=_video(args.video), mirror=args.mirror, model=args.model,
        fullscreen=args.fullscreen, size=_size(args.size), headless=args.headless, clock=args.clock,
        seconds=args.seconds, screenshot=args.screenshot, landmarks_only=_landmarks_only(args),
        results=args.results,
        scoreboard=args.scoreboard, press=tuple(args.press), mute=args.mute, launched=LAUNCHED,
    )
    return opts


def _after_match(args: argparse.Namespace, opts, report: dict) -> None:
    """Print the headline, keep the lesson report, and refuse (or warn about) a partial match."""
    from gesture_gym.errors import UserError

    if opts.headless and (headline := report.get("outcome", {}).get("headline")):
        sys.stdout.write(f"{headline}\n")
    if report.get("turns"):
        from gesture_gym.commands.report import keep_match

        where = keep_match(report, opts.scoreboard, opts.results)
        sys.stderr.write(f"gesture-gym play: today's lesson report: {where}\n")
    partial = report.get("partial")
    if partial and partial.get("why") == "the clip ended":
        said = (f"the clip ended with {partial['rounds_finished']} of {partial['rounds']} rounds "
                f"finished: the results are marked partial")
        if not args.allow_partial:
            raise UserError(f"{said}; pass --allow-partial to accept it, or ask for fewer --rounds")
        sys.stderr.write(f"gesture-gym play: warning: {said}\n")


def _ends_after_the_match(opts):
    """Headless on the wall clock (a camera, or the keys) nobody can press Esc or type a name: end a
    few seconds after the match would, as a clip's end ends it (#30: `--camera URL --rounds 1` ran on)."""
    from gesture_gym.play.fit import match_seconds

    seconds = match_seconds(opts.game, opts.game.match.rounds) + 5.0
    sys.stderr.write(f"gesture-gym play: headless: it ends after the match, {seconds:.0f} s from the start "
                     "(--seconds S to choose)\n")
    return replace(opts, seconds=seconds)


def _video(spec: str | None) -> str | None:
    """`--video demo` is the shipped demo clip (unless a file of that name is here)."""
    if spec == "demo" and not Path(spec).exists():
        from gesture_gym.resources import demo_clip

        return str(demo_clip())
    return spec


def _agents(args: argparse.Namespace) -> tuple[str | None, tuple[str, ...]]:
    """(the one --policy, or None; the league's files): several files only in league mode."""
    from gesture_gym.errors import UserError
    from gesture_gym.game.plans import LEAGUE_MAX

    if not game_modes.get(args.mode).from_files:
        if len(args.policy) > 1:
            raise UserError("several --policy files race only in --mode league: give one, or add "
                            "--mode league")
        return (args.policy[0] if args.policy else None), ()
    if not args.policy:  # the env's agent ladder, levels 1-5, against the hands
        from gesture_gym.game.ladder import ladder_dir, load_ladder

        try:
            return None, tuple(str(lv.policy) for lv in load_ladder(args.env))
        except UserError:
            have = sorted(p.stem for p in ladder_dir().glob("*.json") if "-" not in p.stem)
            raise UserError(f"--mode league without --policy races the env's agent ladder, and {args.env} "
                            f"has none (ladders: {', '.join(have) or 'none'}): give --policy FILE (repeat) "
                            "or --policy FOLDER") from None
    from gesture_gym.game.league import agent_files  # torch: only for a league, behind this check

    files = agent_files(args.policy)
    if len(files) > LEAGUE_MAX:
        raise UserError(f"{len(files)} agents: the window races at most {LEAGUE_MAX}; rank them all with "
                        f"`gesture-gym league {' '.join(args.policy)} --env {args.env}`")
    return None, tuple(str(f) for f in files)


def _no_display(opts, args: argparse.Namespace):
    """No screen to open a window on: play headless and keep the last frame and the results.

    With no camera either (and no clip asked for), the shipped demo clip plays, on its own clock;
    with a camera, one round on the wall clock.
    """
    from gesture_gym.vision.camera import probe_camera

    out = Path("out/play")
    out.mkdir(parents=True, exist_ok=True)
    screenshot, results = args.screenshot or str(out / "screen.png"), args.results or str(out / "results.json")
    if opts.video is None and opts.camera is None and probe_camera(0) is None:
        sys.stderr.write(f"gesture-gym play: no display and no camera, so the demo clip plays headless "
                         f"(`--video demo`): the last frame goes to {screenshot} and the results to "
                         f"{results} (on a desktop the window opens)\n")
        return replace(opts, video=_video("demo"), headless=True, seconds=args.seconds,
                       screenshot=screenshot, results=results)
    seconds = args.seconds or (args.countdown if args.countdown is not None else 3) + (
        args.round_seconds or 15) + 2
    sys.stderr.write(f"gesture-gym play: no display, so {seconds:.0f} s run headless: the last frame goes "
                     f"to {screenshot} and the results to {results} (on a desktop the window opens)\n")
    return replace(opts, headless=True, seconds=seconds, screenshot=screenshot, results=results,
                   game=replace(opts.game, results=results))
