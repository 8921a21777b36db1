"""`gesture-gym train`: train a DDPG policy on an env; write the policy, manifest, log and curve."""

from __future__ import annotations

import argparse
import shlex
import sys
import time
from pathlib import Path
from typing import Any

from gesture_gym.commands import train_polish
from gesture_gym.commands.checks import COUNT, SEED, integer, number
from gesture_gym.commands.help_groups import group_flags
from gesture_gym.commands.interrupts import first_ctrl_c_stops
from gesture_gym.commands.run_folder import RunFolder, check_name, move_aside
from gesture_gym.commands.train_record import HYPER, command_line, write_log
from gesture_gym.errors import UserError


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "train", help="train a DDPG agent (progress bar, CSV log, curve, checkpoints, policy)",
        description="Train DDPG on an env. Writes NAME.pt + NAME.json (the policy and its "
                    "manifest), NAME-log.csv, NAME-curve.png and NAME.ckpt (for --resume) in --out.")
    p.add_argument("--env", default=None, help="env short name or Gymnasium id (default "
                   "pendulum; with --resume, the checkpoint's)")
    p.add_argument("--episodes", type=integer(0, 10_000_000), default=None,
                   help="episodes in all (default 200; 0 with --init and --polish: polish only)")
    p.add_argument("--seed", type=SEED, default=None, help="random seed (default 0)")
    p.add_argument("--out", type=Path, default=None,
                   help="output folder (default runs/ENV-seedS)")
    p.add_argument("--name", default=None, help="file name stem in --out (default: the env name)")
    p.add_argument("--resume", action="store_true",
                   help="continue the checkpoint in --out (with its settings)")
    p.add_argument("--force", action="store_true", help="start over even if --out holds a run")
    p.add_argument("--watch", action="store_true", help="show training live in a window")
    p.add_argument("--render-every", type=COUNT, default=10,
                   help="with --watch: draw every Nth episode step by step (default 10)")
    p.add_argument("--watch-speed", type=number(0, 1000, lo_open=True), default=3.0,
                   help="with --watch: drawn episodes run at this multiple of real time (default 3)")
    p.add_argument("--checkpoint-every", type=COUNT, default=10,
                   help="episodes between checkpoints (default 10)")
    p.add_argument("--keep-best", type=integer(0, 10_000_000), default=0, metavar="N",
                   help="every N episodes validate the policy (seeds apart from the evaluation's) "
                        "and ship the best one instead of the last (default 0: the last)")
    p.add_argument("--val-episodes", type=COUNT, default=20,
                   help="with --keep-best: validation episodes (default 20)")
    p.add_argument("--val-seed", type=SEED, default=100_000,
                   help="with --keep-best: first validation seed (default 100000)")
    p.add_argument("--eval-episodes", type=COUNT, default=100,
                   help="evaluation episodes at the end (default 100)")
    p.add_argument("--eval-seed", type=SEED, default=1000,
                   help="first evaluation seed (default 1000)")
    for flag, field, typ, help_ in HYPER:
        if field == "hidden":
            p.add_argument(flag, type=typ, nargs="+", default=None, help=help_)
        else:
            p.add_argument(flag, type=typ, default=None, help=help_)
    p.add_argument("--snapshot-at", type=COUNT, nargs="+", default=[], metavar="EP",
                   help="also write the policy after these episodes (NAME-epEP.pt + .json, "
                        "evaluated like the final one): the rungs of an agent ladder")
    p.add_argument("--init", type=Path, default=None, metavar="POLICY",
                   help="start from this policy's actor (and its critic, if written beside it "
                        "with --with-critic) instead of fresh networks: to polish a policy")
    p.add_argument("--with-critic", action="store_true",
                   help="write the critic beside each policy (NAME-critic.pt): for the value map")
    p.add_argument("--until-competent", action="store_true",
                   help="train with the env's in-class settings until it meets its competence "
                        "target (validated every few episodes) or --budget runs out; without "
                        "--out, keep it in the data folder (see `gesture-gym eval --list`)")
    p.add_argument("--budget", type=number(0, 86_400, lo_open=True), default=None, metavar="SECONDS",
                   help="with --until-competent: the time budget (default 60)")
    p.add_argument("--record-competence", action="store_true",
                   help="validate every few episodes and record in the manifest when the env's "
                        "competence target was first met (without stopping; sweeps use it)")
    p.add_argument("--truncation-as-terminal", action="store_true", default=None,
                   help="reproduce the source page's bug: treat a time limit as a terminal state "
                        "(drops the bootstrap at every truncation)")
    p.add_argument("--td3", action="store_true", default=None,
                   help="TD3 instead of DDPG: twin critics, target policy smoothing, delayed "
                        "actor updates (CleanRL's settings)")
    train_polish.add_arguments(p)
    group_flags(p, FLAG_GROUPS, "the learning algorithm's settings (defaults: CleanRL's DDPG)")
    p.set_defaults(run=run)


# train --help's headings, the common flags first; a flag not named here is one of the algorithm's
FLAG_GROUPS = (
    ("the common flags", ("--env", "--episodes", "--until-competent", "--budget", "--seed", "--out",
                          "--name", "--watch")),
    ("continue a run, or start from a policy", ("--resume", "--force", "--init", "--checkpoint-every")),
    ("the watch window", ("--render-every", "--watch-speed")),
    ("what is kept: validation, evaluation, snapshots",
     ("--keep-best", "--val-episodes", "--val-seed", "--eval-episodes", "--eval-seed", "--snapshot-at",
      "--with-critic", "--record-competence")),
    ("polish a trained policy (evolution strategies after DDPG)", ("--polish*",)),
)


def _given_hyper(args: argparse.Namespace) -> dict[str, Any]:
    given = {field: getattr(args, field) for _, field, _, _ in HYPER
             if getattr(args, field) is not None}
    if "hidden" in given:
        given["hidden"] = tuple(given["hidden"])
    if args.truncation_as_terminal:
        given["truncation_as_terminal"] = True
    if getattr(args, "td3", None):
        given["td3"] = True
    return given


def run(args: argparse.Namespace) -> int:
    from gesture_gym.agents.ddpg import DDPGConfig
    from gesture_gym.agents.train import Trainer
    from gesture_gym.envs import get_spec

    env_name = args.env
    if env_name is None and args.resume and args.out is not None and args.name is None:
        found = sorted(args.out.glob("*.ckpt"))
        if len(found) == 1:
            env_name = Trainer.checkpoint_env(found[0])
            args.name = found[0].stem if found[0].stem != env_name else None
    spec = get_spec(env_name or "pendulum")
    seed = 0 if args.seed is None else args.seed
    competent = competence_mode(args, spec.name)
    out: Path = args.out if args.out is not None else Path("runs") / f"{spec.name}-seed{seed}"
    name = check_name(args.name) if args.name else spec.name
    if competent is not None:
        out, name = competent.place(args, out, name)
    paths = {k: out / f"{name}{suffix}" for k, suffix in (
        ("policy", ".pt"), ("ckpt", ".ckpt"), ("log", "-log.csv"), ("curve", "-curve.png"))}
    given = _given_hyper(args)
    init = getattr(args, "init", None)
    if init is not None and args.resume:
        raise UserError("--init starts a run from a policy; --resume continues one: drop --init")
    if init is not None and not init.is_file():
        raise UserError(f"--init {init} not found: give a policy .pt written by "
                        "`gesture-gym train`")
    args.polish_config = train_polish.polish_config(args, spec.env_id)
    if args.episodes == 0 and (init is None or args.polish_config is None or args.resume):
        raise UserError("--episodes 0 polishes a policy without training: give --init POLICY "
                        "and --polish GENERATIONS (or train at least one episode)")
    if not args.resume:
        batch = given.get("batch_size", DDPGConfig.batch_size)
        if given.get("buffer_size", DDPGConfig.buffer_size) < batch:
            raise UserError(f"--buffer-size must be at least --batch-size ({batch}): a minibatch "
                            "is drawn from the buffer")
    with RunFolder(out):
        return _train(args, spec, seed, out, name, paths, given, competent)


def _train(args: argparse.Namespace, spec: Any, seed: int, out: Path, name: str,
           paths: dict[str, Path], given: dict[str, Any], competent: Any) -> int:
    """Train in the checked, locked --out folder."""
    from gesture_gym.agents.ddpg import DDPGConfig
    from gesture_gym.agents.evaluate import evaluate
    from gesture_gym.agents.policy import save_policy
    from gesture_gym.agents.snapshots import save_critic, write_snapshot
    from gesture_gym.agents.train import Trainer, TrainingDiverged
    from gesture_gym.progress import Progress

    render_mode = "rgb_array" if args.watch else None
    if args.resume:
        trainer = Trainer.from_checkpoint(paths["ckpt"], render_mode=render_mode)
        if trainer.spec.name != spec.name or (args.seed is not None and args.seed != trainer.seed):
            raise UserError(f"{paths['ckpt']} is a {trainer.spec.name} run with seed "
                            f"{trainer.seed}: drop --env/--seed or point --out at that run")
        clash = [k for k, v in given.items() if getattr(trainer.config, k) != v]
        if clash:
            raise UserError(f"--resume keeps the checkpoint's settings; drop "
                            f"{', '.join('--' + k.replace('_', '-') for k in clash)}")
        if args.episodes is not None:
            if args.episodes < trainer.episode:
                raise UserError(f"{paths['ckpt']} has trained {trainer.episode} episodes already: "
                                f"give --episodes {trainer.episode} or more, or drop --episodes")
            trainer.config.episodes = args.episodes
        seed = trainer.seed
        meta = trainer.meta
    else:
        if not args.force and (paths["ckpt"].exists() or paths["policy"].exists()):
            raise UserError(f"{out} already holds a {name} run: add --resume to continue it or "
                            "--force to start over")
        try:
            episodes = {"episodes": args.episodes} if args.episodes is not None else {}
            config = (competent.config(spec.name, {**given, **episodes}) if competent is not None
                      else DDPGConfig(**given, **episodes))
        except ValueError as exc:
            raise UserError(f"{exc}: fix the flag") from None
        if getattr(args, "init", None) is not None:
            from gesture_gym.agents.warm_start import check_init

            init_manifest = check_init(args.init, spec.name, config)
        if args.force:
            old = [*paths.values(), paths["policy"].with_suffix(".json"),
                   out / f"{name}-polish-log.csv"]
            aside = move_aside(out, name, old)
            if aside is not None:
                sys.stderr.write(f"--force: moved the old {name} run to {aside}\n")
        trainer = Trainer(spec.name, config, seed, render_mode=render_mode)
        meta = trainer.meta
        meta["commands"] = []
        if getattr(args, "init", None) is not None:
            from gesture_gym.agents.warm_start import warm_start

            meta["init"] = warm_start(trainer, args.init, init_manifest)
            if meta["init"]["critic"] is None:
                sys.stderr.write(f"--init: {args.init} has no critic beside it (train it with "
                                 "--with-critic); the critic starts fresh\n")
    total = trainer.config.episodes
    cmd = command_line(args, spec.name, seed, total, out)
    meta.setdefault("commands", []).append(cmd)

    view = None
    if args.watch:
        from gesture_gym.ui.train_view import TrainView

        view = TrainView(spec.name, total, args.render_every, args.watch_speed,
                         float(trainer.env.metadata.get("render_fps", 30)))
        for s in trainer.history:
            view.episode_done(s.episode, s.ret, s.moving_avg, s.steps_per_s, s.steps)

    def save_all(final: bool) -> None:
        trainer.save_checkpoint(paths["ckpt"])
        rows = [s.to_row() for s in trainer.history]
        write_log(paths["log"], rows)
        if final and trainer.history:
            from gesture_gym.ui.train_view import save_curve

            save_curve(paths["curve"], [s.ret for s in trainer.history],
                       [s.moving_avg for s in trainer.history],
                       f"{'TD3' if trainer.config.td3 else 'DDPG'} on {spec.name} (seed {seed}): "
                       "learning curve")

    tty_bar = Progress(total if competent is None else None, f"train {spec.name}")
    tty_bar.n = trainer.episode
    every = max(1, total // 10)
    on_step = None
    if view is not None:
        def on_step(t: Trainer) -> None:
            ep = t.episode + 1
            rgb = t.env.render() if view.shows(ep) else None
            view.step(rgb, ep, t.episode_step)
            if view.closed:
                t.request_stop()
    record = None
    if args.record_competence:
        from gesture_gym.commands.train_competent import CompetenceLog

        record = CompetenceLog(spec.name)
    episodes_iter = (trainer.run(on_step=on_step) if competent is None
                     else competent.start(trainer).run(on_step=on_step))
    with first_ctrl_c_stops(trainer.request_stop) as interrupted:
        try:
            for stats in episodes_iter:
                tty_bar.update(1, ret=round(stats.ret, 1), avg=round(stats.moving_avg, 1),
                               sps=int(stats.steps_per_s))
                if view is not None:
                    view.episode_done(stats.episode, stats.ret, stats.moving_avg, stats.steps_per_s,
                                      stats.steps)
                if record is not None:
                    record.episode_done(trainer)
                if competent is not None:
                    competent.episode_done(stats, tty_bar)
                elif not tty_bar.enabled and (stats.episode % every == 0 or stats.episode == total):
                    sys.stderr.write(f"episode {stats.episode}/{total}: return {stats.ret:.1f}, "
                                     f"average {stats.moving_avg:.1f}, {stats.steps_per_s:.0f} steps/s\n")
                if args.keep_best and stats.episode % args.keep_best == 0:
                    trainer.validate(args.val_episodes, args.val_seed)
                if stats.episode in args.snapshot_at:
                    write_snapshot(trainer, out, name, cmd, args)
                if stats.episode % args.checkpoint_every == 0:
                    save_all(final=False)
        except TrainingDiverged as exc:
            save_all(final=False)  # the trainer is back at its last finite episode
            raise UserError(f"{exc} (kept in {paths['ckpt']})") from None
        finally:
            tty_bar.close()
            if view is not None:
                view.close()

    stopped = trainer.stopped
    t0 = time.perf_counter()
    actor_state = trainer.agent.actor_state_dict()
    selection: dict[str, Any] = {"rule": "the weights at the end of training"}
    if args.keep_best and trainer.history:
        trainer.validate(args.val_episodes, args.val_seed)  # the last weights may be the best
        best = trainer.best
        assert best is not None
        actor_state = best["actor"]
        selection = {"rule": f"best validation mean, checked every {args.keep_best} episodes and "
                             "at the end", "episode": best["episode"], "steps": best["steps"],
                     "validation": {k: best[k] for k in ("episodes", "seed", "mean", "min")}}
    polish_record, polish_stopped = None, False
    polish = getattr(args, "polish_config", None)
    if polish is not None and (trainer.history or args.init is not None) and not stopped:
        actor_state, polish_record, polish_stopped = train_polish.polish(
            trainer, actor_state, polish, seed, out / f"{name}-polish-log.csv")
    policy = trainer.policy(actor_state)
    result = evaluate(policy.act, policy.make_env, args.eval_episodes, args.eval_seed)
    manifest = trainer.manifest()
    manifest["selection"] = selection
    if polish_record is not None:
        manifest["polish"] = polish_record
    manifest["evaluation"] = result.to_dict()
    manifest["command"] = cmd if len(meta["commands"]) == 1 else " && ".join(meta["commands"])
    manifest["commands"] = list(meta["commands"])
    manifest["created"] = time.strftime("%Y-%m-%dT%H:%M:%S%z")
    manifest["training"]["complete"] = trainer.done
    if competent is not None:
        manifest["competence"] = competent.record()
    if record is not None:
        manifest["competence_record"] = record.record()
    save_all(final=True)
    if args.with_critic:
        manifest["critic"] = save_critic(paths["policy"], trainer)
    save_policy(paths["policy"], actor_state, manifest)
    trainer.close()
    eval_s = time.perf_counter() - t0
    done = f"{trainer.episode}/{total} episodes, {trainer.steps} steps in {trainer.wall:.1f} s"
    if competent is None:
        print(f"{'stopped' if stopped else 'trained'} {spec.name}: {done}")
    if "episode" in selection:
        print(f"kept the policy of episode {selection['episode']} (validation mean "
              f"{selection['validation']['mean']:.1f})")
    if polish_record is not None:
        print(train_polish.summary(polish_record))
    print(f"evaluation: {result.line()} ({eval_s:.1f} s)")
    others = [str(paths[k]) for k in ("log", "curve", "ckpt") if paths[k].exists()]
    if polish_record is not None:
        others.insert(1, str(out / str(polish_record["log"])))
    print(f"wrote {paths['policy']} (+ .json), {', '.join(others)}")
    if competent is not None:
        return competent.report(out, name, interrupted=bool(interrupted))
    if stopped and not trainer.done:
        print(f"continue with: gesture-gym train --out {shlex.quote(out.as_posix())} "
              f"--env {spec.name} --resume")
    return 130 if interrupted or polish_stopped else 0


def competence_mode(args: argparse.Namespace, env_name: str):
    """The --until-competent run's helper (gesture_gym/commands/train_competent.py), or None."""
    if not getattr(args, "until_competent", False):
        if getattr(args, "budget", None) is not None:
            raise UserError("--budget needs --until-competent")
        return None
    from gesture_gym.commands.train_competent import CompetenceMode

    return CompetenceMode(args, env_name)
