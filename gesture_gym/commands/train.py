"""`gesture-gym train`: a thin shell over the training service (gesture_gym.agents.training): flags
generated from the configs' settings, the checks, the callbacks it asks for, the closing lines."""

from __future__ import annotations

import argparse
import shlex
import sys
import time
from pathlib import Path
from typing import Any

from gesture_gym.agents.ddpg_config import DDPGConfig
from gesture_gym.agents.training.config import TrainConfig
from gesture_gym.commands import train_polish
from gesture_gym.commands.config_flags import add_flags, given
from gesture_gym.commands.help_groups import group_flags
from gesture_gym.commands.interrupts import first_ctrl_c_stops
from gesture_gym.commands.run_folder import RunFolder, check_name, move_aside
from gesture_gym.errors import UserError


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "train", help="train a DDPG agent (progress bar, CSV log, curve, checkpoints, policy)",
        description="Train DDPG on an env. Writes NAME.pt + NAME.json (the policy and its "
                    "manifest), NAME-log.csv, NAME-curve.png and NAME.ckpt (for --resume) in --out.")
    p.add_argument("--env", default=None, help="env short name or Gymnasium id (default "
                   "pendulum; with --resume, the checkpoint's)")
    p.add_argument("--out", type=Path, default=None,
                   help="output folder (default runs/ENV-seedS)")
    p.add_argument("--name", default=None, help="file name stem in --out (default: the env name)")
    p.add_argument("--resume", action="store_true",
                   help="continue the checkpoint in --out (with its settings)")
    p.add_argument("--force", action="store_true", help="start over even if --out holds a run")
    p.add_argument("--watch", action="store_true", help="show training live in a window")
    add_flags(p, TrainConfig)
    add_flags(p, DDPGConfig)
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


def run(args: argparse.Namespace) -> int:
    from gesture_gym.agents.training.paths import RunPaths
    from gesture_gym.envs import get_spec

    env_name = args.env
    if env_name is None and args.resume and args.out is not None and args.name is None:
        from gesture_gym.agents.train import Trainer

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
    chosen = {k: v for k, v in given(args, TrainConfig).items() if k != "seed"}
    config = TrainConfig(seed=seed, **chosen)
    _check(args, spec, config)
    if args.init is not None:  # the run writes NAME.pt and NAME.json in --out: never over its --init
        from gesture_gym.outputs import agent_inputs, check_output

        paths = RunPaths(out, name)
        for written in (paths.policy, paths.file(".json")):
            check_output(written, "--out", agent_inputs([args.init]), folder_made=True)
    with RunFolder(out):
        return _train(args, spec, config, RunPaths(out, name), competent)


def _check(args: argparse.Namespace, spec: Any, config: TrainConfig) -> None:
    """The refusals before the folder is touched."""
    init = args.init
    if init is not None and args.resume:
        raise UserError("--init starts a run from a policy; --resume continues one: drop --init")
    if init is not None and not init.is_file():
        raise UserError(f"--init {init} not found: give a policy .pt written by "
                        "`gesture-gym train`")
    config.polish = train_polish.polish_config(args, spec.env_id, config.val_seed)
    if args.episodes == 0 and (init is None or config.polish is None or args.resume):
        raise UserError("--episodes 0 polishes a policy without training: give --init POLICY "
                        "and --polish GENERATIONS (or train at least one episode)")
    if not args.resume:
        ddpg = given(args, DDPGConfig)
        batch = ddpg.get("batch_size", DDPGConfig.batch_size)
        if ddpg.get("buffer_size", DDPGConfig.buffer_size) < batch:
            raise UserError(f"--buffer-size must be at least --batch-size ({batch}): a minibatch "
                            "is drawn from the buffer")


def _resumed(args: argparse.Namespace, spec: Any, paths: Any, ddpg: dict[str, Any]) -> Any:
    """The trainer of --out's checkpoint, once it is known to be this run's."""
    from gesture_gym.agents.train import Trainer

    trainer = Trainer.from_checkpoint(paths.ckpt, render_mode="rgb_array" if args.watch else None)
    if trainer.spec.name != spec.name or (args.seed is not None and args.seed != trainer.seed):
        raise UserError(f"{paths.ckpt} is a {trainer.spec.name} run with seed "
                        f"{trainer.seed}: drop --env/--seed or point --out at that run")
    clash = [k for k, v in ddpg.items() if k != "episodes" and getattr(trainer.config, k) != v]
    if clash:
        raise UserError(f"--resume keeps the checkpoint's settings; drop "
                        f"{', '.join('--' + k.replace('_', '-') for k in clash)}")
    if args.episodes is not None:
        if args.episodes < trainer.episode:
            raise UserError(f"{paths.ckpt} has trained {trainer.episode} episodes already: "
                            f"give --episodes {trainer.episode} or more, or drop --episodes")
        trainer.config.episodes = args.episodes
    return trainer


def _fresh(args: argparse.Namespace, spec: Any, config: TrainConfig, paths: Any,
           ddpg: dict[str, Any], competent: Any) -> Any:
    """A new trainer (from --init's networks if given), the old run moved aside with --force."""
    from gesture_gym.agents.train import Trainer

    if not args.force and (paths.ckpt.exists() or paths.policy.exists()):
        raise UserError(f"{paths.out} already holds a {paths.name} run: add --resume to continue "
                        "it or --force to start over")
    try:
        config.ddpg = (competent.config(spec.name, ddpg) if competent is not None
                       else DDPGConfig(**ddpg))
    except ValueError as exc:
        raise UserError(f"{exc}: fix the flag") from None
    if config.init is not None:
        from gesture_gym.agents.warm_start import check_init

        init_manifest = check_init(config.init, spec.name, config.ddpg)
    if args.force:
        aside = move_aside(paths.out, paths.name, paths.all())
        if aside is not None:
            sys.stderr.write(f"--force: moved the old {paths.name} run to {aside}\n")
    trainer = Trainer(spec.name, config.ddpg, config.seed,
                      render_mode="rgb_array" if args.watch else None)
    trainer.meta["commands"] = []
    if config.init is not None:
        from gesture_gym.agents.warm_start import warm_start

        trainer.meta["init"] = warm_start(trainer, config.init, init_manifest)
        if trainer.meta["init"]["critic"] is None:
            sys.stderr.write(f"--init: {config.init} has no critic beside it (train it with "
                             "--with-critic); the critic starts fresh\n")
    return trainer


def _command(args: argparse.Namespace, spec: Any, config: TrainConfig, paths: Any,
             ddpg: dict[str, Any], run_given: dict[str, Any]) -> str:
    from gesture_gym.agents.training.command import train_command

    polish = (args.polish, train_polish.polish_given(args)) if args.polish else None
    return train_command(spec.name, config.seed, config.ddpg.episodes, paths.out, name=args.name,
                         ddpg=ddpg, run=run_given, polish=polish,
                         tail=("--resume",) if args.resume else ())


def _callbacks(args: argparse.Namespace, config: TrainConfig, trainer: Any, competent: Any
               ) -> list[Any]:
    """The callbacks this run asked for, in the order they see each episode."""
    from gesture_gym.agents.training import callbacks as cb
    from gesture_gym.agents.training.polish import Polish
    from gesture_gym.progress import Progress

    out: list[Any] = []
    total = trainer.config.episodes
    if competent is not None:
        out += competent.start(trainer, Progress(None, f"train {trainer.spec.name}"))
    else:
        out.append(cb.ProgressReport(Progress(total, f"train {trainer.spec.name}"), total))
    if args.watch:
        from gesture_gym.commands.train_watch import Watch  # the window: only for --watch

        out.append(Watch(trainer, total, config.render_every, config.watch_speed))
    if config.record_competence:
        out.append(cb.CompetenceRecord(trainer.spec.name))
    if config.keep_best:
        out.append(cb.KeepBest(config.keep_best, config.val_episodes, config.val_seed))
    if config.snapshot_at:
        out.append(cb.Snapshots(config.snapshot_at))
    from gesture_gym.ui.train_view import save_curve

    out.append(cb.Checkpoint(config.checkpoint_every, curve=save_curve))
    if config.polish is not None:
        out.append(Polish(config.polish, guard=first_ctrl_c_stops))
    return out


def _train(args: argparse.Namespace, spec: Any, config: TrainConfig, paths: Any,
           competent: Any) -> int:
    """Train in the checked, locked --out folder."""
    from gesture_gym.agents.train import TrainingDiverged
    from gesture_gym.agents.training.run import TrainRun

    ddpg = given(args, DDPGConfig)
    if args.resume:
        trainer = _resumed(args, spec, paths, ddpg)
        config.seed, config.ddpg = trainer.seed, trainer.config
    else:
        trainer = _fresh(args, spec, config, paths, ddpg, competent)
    run_given = {k: v for k, v in given(args, TrainConfig).items() if k != "seed"}
    cmd = _command(args, spec, config, paths, ddpg, run_given)
    trainer.meta.setdefault("commands", []).append(cmd)
    callbacks = _callbacks(args, config, trainer, competent)
    run = TrainRun(config, trainer, callbacks, paths=paths, command=cmd)
    with first_ctrl_c_stops(trainer.request_stop) as interrupted:
        try:
            run.train()
        except TrainingDiverged as exc:
            raise UserError(f"{exc} (kept in {paths.ckpt})") from None
    t0 = time.perf_counter()
    path = run.finish()
    trainer.close()
    return _closing(run, path, callbacks, competent, bool(interrupted), time.perf_counter() - t0)


def _closing(run: Any, path: Path, callbacks: list[Any], competent: Any, interrupted: bool,
             eval_s: float) -> int:
    """The closing lines and the exit status."""
    from gesture_gym.agents.training.polish import Polish

    trainer, paths, total = run.trainer, run.paths, run.trainer.config.episodes
    stopped = trainer.stopped
    done = f"{trainer.episode}/{total} episodes, {trainer.steps} steps in {trainer.wall:.1f} s"
    if competent is None:
        print(f"{'stopped' if stopped else 'trained'} {trainer.spec.name}: {done}")
    if "episode" in run.selection:
        print(f"kept the policy of episode {run.selection['episode']} (validation mean "
              f"{run.selection['validation']['mean']:.1f})")
    polish = next((c for c in callbacks if isinstance(c, Polish) and c.record is not None), None)
    if polish is not None:
        print(polish.summary())
    print(f"evaluation: {run.evaluation.line()} ({eval_s:.1f} s)")
    others = [str(p) for p in (paths.log, paths.curve, paths.ckpt) if p.exists()]
    if polish is not None:
        others.insert(1, str(paths.polish_log))
    print(f"wrote {path} (+ .json), {', '.join(others)}")
    if competent is not None:
        return competent.report(paths.out, paths.name, interrupted=interrupted)
    if stopped and not trainer.done:
        print(f"continue with: gesture-gym train --out {shlex.quote(paths.out.as_posix())} "
              f"--env {trainer.spec.name} --resume")
    else:
        print(f"play it: gesture-gym play --env {trainer.spec.name} --policy "
              f"{shlex.quote(path.as_posix())}")
    return 130 if interrupted or (polish is not None and polish.stopped) else 0


def competence_mode(args: argparse.Namespace, env_name: str) -> Any:
    """The --until-competent run's helper (gesture_gym/commands/train_competent.py), or None."""
    if not getattr(args, "until_competent", False):
        if getattr(args, "budget", None) is not None:
            raise UserError("--budget needs --until-competent")
        return None
    from gesture_gym.commands.train_competent import CompetenceMode

    return CompetenceMode(args, env_name)
