"""Train, then challenge (#17): the in-class run (gesture_gym.agents.class_run) as the window sees it: a
fresh DDPG agent learns on a background thread until its env's competence target is met or the
time budget runs out; then it becomes the opponent (and is kept in the data folder)."""

from __future__ import annotations

import math

import numpy as np

from gesture_gym.errors import UserError
from gesture_gym.game.opponents import Opponent
from gesture_gym.game.ratings import Competitor, agent

DEFAULT_BUDGET = 60.0  # seconds: the lesson-sized wait (gesture_gym.agents.competence.DEFAULT_BUDGET)
PICTURE_PERIOD = 0.5  # the learning view is redrawn twice a second (scenes/training.py)


class TrainingRun:
    """`TrainingRun(env, budget)` starts at once; poll `finished` (competent), `out_of_budget`,
    `returns`, `time_left`, `picture()`; `train_on()` after a spent budget; `opponent()`."""

    def __init__(self, env_name: str, budget: float = DEFAULT_BUDGET, seed: int = 0) -> None:
        try:
            from gesture_gym.agents.class_run import ClassTraining
        except ImportError as exc:  # pragma: no cover - the agents package ships with the app
            raise UserError(f"training is not available here ({exc})") from None
        if not (math.isfinite(budget) and budget > 0):
            raise UserError(f"the training budget must be a positive number of seconds, not {budget}: "
                            "use --train-budget 60")
        self.env_name, self.budget = env_name, float(budget)
        self.run = ClassTraining(env_name, budget, seed=seed, picture_period=PICTURE_PERIOD)
        self.target = self.run.target
        self.kept_name: str | None = None
        self.kept_who: Competitor | None = None  # the kept file's identity for the ratings

    # What the window shows -------------------------------------------------------------------
    @property
    def returns(self) -> list[float]:
        return self.run.returns

    @property
    def error(self) -> BaseException | None:
        return self.run.error

    @property
    def finished(self) -> bool:
        """Competent: the challenge can start."""
        return self.run.competent

    @property
    def out_of_budget(self) -> bool:
        return self.run.ended and self.run.outcome.reason == "budget"

    @property
    def time_left(self) -> float:
        return self.run.time_left

    @property
    def episodes_done(self) -> int:
        return self.run.episodes

    @property
    def episodes(self) -> int:
        """The curve's width in episodes: it grows as training goes on."""
        return max(20, int(self.episodes_done * 1.25) + 1)

    @property
    def last_return(self) -> float:
        return self.returns[-1] if self.returns else float("nan")

    @property
    def target_line(self) -> float:
        """The target on the return axis (CartPole's: the whole episode's 500)."""
        return float(self.target.target)

    def line(self) -> str:
        return self.run.line()

    def picture(self) -> np.ndarray | None:
        return self.run.picture()

    def out_of_time(self) -> tuple[str, list[str], list[tuple[str, str]], str]:
        """The out-of-budget screen in plain words: a title, why it did not fit, the keys and what
        each does, and what to do before the next class."""
        o, t = self.run.outcome, self.target
        best = max((c.score for c in o.checks), default=None)
        if t.rule == "share":
            need = f"{math.ceil(t.share * t.episodes - 1e-9)} of {t.episodes} test runs reaching {t.target:g}"
            shown = "none yet" if best is None else f"{round(best * t.episodes)} of {t.episodes}"
        else:
            need = f"an average of {t.target:g} or better over {t.episodes} test runs"
            shown = "none yet" if best is None else f"{best:.0f}"
        why = [f"In {o.seconds:.0f} s it trained {o.episodes} episodes; its best test: {shown}. Before it "
               f"plays you it needs {need}.",
               "Training takes longer on a busy or older computer (a browser, a video call)."]
        keys = [("T", f"train {self.budget:.0f} s more, from where it stopped"),
                ("Enter", "play the agent that comes with the game instead (it is already trained)")]
        return (f"NOT READY AFTER {o.seconds:.0f} s", why, keys,
                f"Before the next class: gesture-gym train --until-competent --env {self.env_name}")

    # What the teacher can do -----------------------------------------------------------------
    def train_on(self) -> None:
        """T after a spent budget: another budget's worth, from where it stopped."""
        self.run.train_on(self.budget)

    def keep(self) -> str:
        """Save the agent in the data folder (once); its name for `--policy`."""
        if self.kept_name is None:
            kept = self.run.keep()
            self.kept_name = kept.stem
            self.kept_who = agent(kept, f"kept {kept.stem}")
        return self.kept_name

    def opponent(self) -> Opponent:
        """The trained policy as the agent to beat."""
        policy = self.run.policy()
        note = f"{self.run.outcome.line(self.target)}; kept as {self.keep()}"
        return Opponent("fresh DDPG agent", policy.act, note, self.env_name, self.kept_who)

    def record(self) -> dict:
        """This T as the results JSON's machine record keeps it: episodes, wall seconds, budget,
        whether it became competent, the training's CPU seconds and the window's other threads'."""
        ct = self.run
        return {"env": self.env_name, "episodes": ct.episodes, "wall_s": round(ct.run.elapsed, 2),
                "budget_s": round(ct.run.budget, 2), "competent": ct.competent,
                "cpu_s": round(ct.cpu_s, 2), "window_cpu_s": round(max(0.0, ct.process_cpu_s - ct.cpu_s), 2)}

    def stop(self) -> None:
        self.run.stop()  # closes the env without quitting pygame under the window
