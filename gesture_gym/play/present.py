"""Session -> the view dataclasses the panels draw (GameFrame, LaneView, GaugeView, ResultsView, ...).

A new thing on screen is a field on a view dataclass (gesture_gym/ui) and a line here that fills it.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from gesture_gym import envs
from gesture_gym.control import mappings
from gesture_gym.game import families
from gesture_gym.game.plans import AGENT
from gesture_gym.play.pictures import RoundPictures
from gesture_gym.play.present_gauges import Gauges
from gesture_gym.play.present_results import COLOURS, ResultsPresenter
from gesture_gym.play.session import Session
from gesture_gym.ui import text, theme
from gesture_gym.ui.game_view import GameFrame, LaneView
from gesture_gym.ui.panels import px
from gesture_gym.ui.plots import learning_curve

DONE, READY = (90, 95, 110), (90, 95, 110)


class Presenter:
    """Builds what the screen shows from the session and the scene being played; the ends of turns
    and matches are its `results` presenter's."""

    def __init__(self, session: Session, camera_note: str = text.NO_CAMERA_NOTE) -> None:
        self.s = session
        self.camera_note = camera_note
        self.scene: Any = None  # the base scene (the app keeps it current)
        self._env_cache: dict[int, tuple[int, Any]] = {}
        self.pictures = RoundPictures()  # the last round's plots, drawn once
        self.results = ResultsPresenter(session)
        self.gauges = Gauges(session)  # the players' and the agent's action gauges
        self.lane_size, self.unit = (640, 480), 1.0  # a lane's picture area as last drawn (drawn_at)
        self.snapshots: dict[str, LaneView] = {}  # how each lane played this round looked at its end

    @property
    def phase(self) -> str:
        return getattr(self.scene, "name", "countdown")

    @property
    def trainer(self):
        return getattr(self.scene, "run", None)

    def new_turn(self, turn: int) -> None:
        """A turn begins: the env pictures are made afresh; a round's first turn forgets the last
        round's lanes."""
        self._env_cache.clear()
        if turn == 1:
            self.snapshots = {}

    def keep_lanes(self, lanes) -> None:
        """A turn ended: keep how each of its lanes looks now, shown while the round's next turns play."""
        for i, lane in enumerate(lanes):
            self.snapshots[lane.plan.owner] = self.lane_view(lane, live=False, key=i)

    def _env_image(self, key: int, arena) -> Any:
        cached = self._env_cache.get(key)
        if cached is None or cached[0] != arena.version:
            if self.s.render_mode is None:
                return None
            cached = (arena.version, arena.render())
            self._env_cache[key] = cached
        return cached[1]

    def lane_view(self, lane, live: bool = True, key: int = 0) -> LaneView:
        s = self.s
        owner = lane.plan.owner
        colour = COLOURS.get(owner, theme.TEXT)
        if lane.plan.combine == "add":
            title = "AGENT + " + ("YOUR PUSH" if s.config.players == 1 else "PUSHES")
        elif lane.plan.combine == "blend":
            title = f"{s.name_of('p1')} + AGENT"
        else:
            title = s.name_of(owner)
        if owner == AGENT and s.level is not None:
            title += f"  LEVEL {s.level.level}"
        score = lane.score
        big, label = text.headline(score)
        if live and self.phase == "playing" and score.normalised is not None and s.turn is not None:
            from gesture_gym.game.lead import round_points

            big, label = f"{round_points(score, s.turn.total_steps):.0f}", "score so far / 100"
        image = self._env_image(key, lane.arena) if live else self._env_cache.get(key, (0, None))[1]
        over = live and self.phase in ("turn_over", "results", "scoreboard")  # the turn has ended
        badge, badge_colour = ("PLAYING", (25, 27, 34)) if live and not over else ("DONE", DONE)
        if live and self.phase == "countdown":
            badge, badge_colour = ("READY", READY)
        elif live and self.phase == "playing" and not s.sim.running:
            badge, badge_colour = ("PAUSED", theme.BAD)
        if live and score.rules.shows_fall and lane.arena.episode.steps == 0 and score.falls:
            badge, badge_colour = ("FELL", theme.BAD)
        rows = text.score_rows(score, headline=False)
        if s.opts.classroom:  # the raw return tucked away (the results and the report keep it)
            rows = [row for row in rows if row[0] != "Return"]
        view = LaneView(title, colour, image, big, label, rows, badge, badge_colour)
        if s.config.game_mode.from_files:
            agent = s.league.get(owner)
            view.note = f"{label}  |  {agent.name.removesuffix(' agent') if agent else 'your hand'}"
            if live and self.phase == "playing" and s.turn is not None:
                view.badge, view.badge_colour = f"#{self._ranks().get(owner, '-')}", (25, 27, 34)
        return view

    def _ranks(self) -> dict[str, int]:
        """League: each lane's place by its score so far (1 = best)."""
        lanes = sorted(self.s.turn.lanes, key=lambda la: la.score.points, reverse=True)
        return {la.plan.owner: i + 1 for i, la in enumerate(lanes)}

    def standings(self) -> list[tuple[str, str, tuple[int, int, int], str]]:
        """League: (rank, name, colour, headline) for every lane of the turn, best first."""
        s = self.s
        if not s.config.game_mode.from_files or s.turn is None:
            return []
        ranks = self._ranks()
        from gesture_gym.game.lead import round_points

        def shown(score) -> str:  # a 0-100 score as it builds up over the round, not as it swings
            return f"{round_points(score, s.turn.total_steps):.0f}" if score.normalised is not None \
                else text.headline(score)[0]

        rows = [(str(ranks[la.plan.owner]), s.match.names.get(la.plan.owner, la.plan.owner),
                 COLOURS.get(la.plan.owner, theme.TEXT), shown(la.score)) for la in s.turn.lanes]
        return sorted(rows, key=lambda r: int(r[0]))

    def frame(self) -> GameFrame:
        """The game screen's content now."""
        s = self.s
        turn, cfg = s.turn, s.config
        lanes: list[LaneView] = []
        if turn is not None:
            live = {lane.plan.owner: (i, lane) for i, lane in enumerate(turn.lanes)}
            for owner in cfg.game_mode.lane_order(list(live), cfg.players):
                if owner in live:
                    i, lane = live[owner]
                    lanes.append(self.lane_view(lane, key=i))
                elif owner in self.snapshots:
                    lanes.append(self.snapshots[owner])
                else:
                    lanes.append(LaneView(s.name_of(owner), COLOURS[owner], None, "-",
                                          "waits for its turn", [], "NEXT", DONE,
                                          note="plays next, from the same start"))
        elif self.trainer is not None:
            lanes += self._training_lanes(self.trainer)
        return GameFrame(
            mode=cfg.mode, league=cfg.game_mode.from_files, env_title=env_title(s.spec.name), info=self.info(),
            round_text=self.round_text(), time_text=self.time_text(), turn_text=self.turn_text(),
            inputs=[] if self.phase == "training" else  # nobody steers while the agent learns
            [(h.id.upper(), h.source, theme.GOOD if h.source == "HAND" else theme.WARN) for h in s.humans],
            camera=s.camera, hands=s.hands if s.has_camera else (),
            hand_colours=[COLOURS["p1"], COLOURS["p2"]] if cfg.players == 2 else [theme.SKELETON],
            hand_state=s.hand_state if s.has_camera and s.humans else "tracking",
            camera_note=self.camera_note, split=cfg.players == 2, gauges=self.gauges.views(), lanes=lanes,
            tips=self.tips(), standings=self.standings(),
        )

    def drawn_at(self, lay) -> None:
        """The layout the screen was last drawn with: pictures made here are made at their lane's size."""
        self.lane_size, self.unit = tuple(lay.lanes[-1][1].size), lay.unit

    def _training_lanes(self, t) -> list[LaneView]:
        rets = t.returns
        best = f"{max(rets):.0f}" if rets else "-"
        last = f"{rets[-1]:.0f}" if rets else "-"  # no episode yet: a dash, not nan
        avg = f"{np.mean(rets[-10:]):.0f}" if rets else "-"
        checks = t.run.checks
        val = "-" if not checks else (f"{checks[-1].score:.0%}" if t.target.rule == "share"
                                      else f"{checks[-1].score:.0f}")
        status, colour = ("OUT OF TIME", theme.WARN) if t.out_of_budget else ("TRAINING", theme.GOOD)
        learning = LaneView("AGENT LEARNING", theme.AGENT, t.picture(), f"{t.episodes_done}",
                            "episodes", [("Last", last), ("Best", best),
                                         ("Validation", val)],
                            status, colour, note=t.line() if t.out_of_budget else "starting...")
        low, high = families.of_env(self.s.spec.name).return_range
        curve = learning_curve(rets, self.lane_size, t.episodes, low, high, target=t.target_line,
                               label_size=px(self.unit, 30))
        # the big number is the training returns' average; the target is the validation's
        return [learning, LaneView("LEARNING CURVE", theme.WARN, curve, avg,
                                   f"average of the last {min(10, len(rets)) or 10} episodes",
                                   list(t.target.short()))]

    def tips(self) -> list[str]:
        """How to play, in a line or three, for this env, mode and input."""
        s = self.s
        mapping = s.opts.hand.mapping or s.spec.default_mapping
        rules = families.get(s.spec.family)
        lines = []
        if self.trainer is not None and self.trainer.out_of_budget:
            return [self.trainer.line(), f"T: train {self.trainer.budget:.0f} s more",
                    "Enter: play the agent that comes with the game"]
        if self.trainer is not None:
            return [f"The agent trains until {self.trainer.target.describe()}, then you play it",
                    "R: stop training and play the shipped agent"]
        mode = s.config.game_mode
        if mode.fixed_tips:
            return list(mode.fixed_tips)
        if goal := mode.goal_line(rules):
            lines.append(goal)
        if s.has_camera:
            lines.append(mappings.tip(mapping))
            if s.config.players == 2:
                lines.append("P1 left half, P2 right half")
        if s.config.players == 2:
            lines.append("Keys: P1 A / D, P2 arrows")
        else:
            lines.append("No hand? Arrows or mouse steer" if s.has_camera else "Arrows (or A / D) steer")
        return lines

    def info(self) -> str:
        s = self.s
        if s.opts.classroom:  # on a projector: the settings line is for the teacher, not the class
            return ""
        rate = s.sim.rate
        parts = [f"slow motion {rate:g}x, for everyone" if rate < 1 else "real time"]
        if s.spec.note:
            parts.append(s.spec.note)
        if self.trainer is not None:
            parts.append(f"a fresh DDPG agent learns until {self.trainer.target.describe()} "
                         f"(at most {self.trainer.budget:.0f} s), then you play it")
        elif s.opponent is not None:
            o = s.opponent
            parts.append(f"agent: {o.name}" + (f" ({o.note})" if o.note else ""))
        elif s.league:
            parts.append(f"{len(s.league)} agents from files")
        if s.config.game_mode.shares:
            parts.append(f"your share {s.assist_share:.0%} (Up / Down)")
        elif len(parts) < 3:
            parts.append(s.config.game_mode.help)
        return "   |   ".join(parts)

    def round_text(self) -> str:
        if self.phase == "training":  # no round is being played while the agent learns
            return "Training"
        plan, cfg = self.s.match.plan, self.s.config
        if self.phase == "turn_over" and self.s.match.results:  # the banner's turn, not the next one
            plan = self.s.match.results[-1].plan
        out = f"Round {plan.round}/{cfg.rounds}"
        per_round = len(self.s.match.plans_of_round(plan.round))
        if per_round > 1:
            out += f"  turn {plan.turn}/{per_round}"
        return out

    def time_text(self) -> str:
        if self.trainer is not None:  # the training budget, not a round's clock
            return "out of time" if self.trainer.out_of_budget else \
                f"budget {self.trainer.time_left:.0f} of {self.trainer.budget:.0f} s"
        if self.s.turn is None:
            return ""
        if self.phase in ("results", "scoreboard"):
            return "match over"
        if self.phase == "turn_over":
            return "round over" if self.s.match.plans_of_round(self.s.match.results[-1].plan.round)[-1] \
                == self.s.match.results[-1].plan else "turn over"
        return f"{self.s.turn.time_left:4.1f} s left"

    def turn_text(self) -> str:
        s = self.s
        if self.phase == "playing" and s.turn is not None and len(s.turn.lanes) > 1 and s.turn.clock.k:
            from gesture_gym.game.lead import lead, lead_text

            scores = {lane.plan.owner: lane.score for lane in s.turn.lanes}
            return lead_text(lead(scores, s.turn.total_steps), s.name_of)
        if self.phase == "training":
            return "not competent in time" if self.trainer.out_of_budget else "the agent is learning"
        return s.config.game_mode.turn_text(s.match.plan.players[0], s.config.players, s.match.names)

    def value_view(self):
        """The V overlay's view: the value map and, for each lane now, V(s) and the torque."""
        import math

        from gesture_gym.agents.value_map import value_and_torque
        from gesture_gym.ui.value_overlay import ValueDot, ValueOverlayView

        s = self.s
        model = s.value_map()
        if model is None or s.turn is None:
            return None
        act, critic, vmap = model
        dots = []
        for lane in s.turn.lanes:
            obs = np.asarray(lane.arena.obs, np.float64)
            theta, speed = math.atan2(obs[1], obs[0]), float(obs[2])
            v, u = value_and_torque(act, critic, [theta], [speed])
            dots.append(ValueDot(lane.plan.owner, s.name_of(lane.plan.owner, short=True), theta, speed,
                                 float(v[0]), float(u[0])))
        return ValueOverlayView(vmap.theta, vmap.speed, vmap.value, tuple(dots))

    def debug_lines(self) -> list[str]:
        s = self.s
        m = s.metrics
        lat = sorted(m.latency_ms)
        p50 = lat[len(lat) // 2] if lat else float("nan")
        p95 = lat[min(len(lat) - 1, int(0.95 * len(lat)))] if lat else float("nan")
        dt = s.turn.dt if s.turn is not None else float("nan")
        return [
            f"draw {m.rate(m.draws):5.1f} fps",
            f"tracking {m.rate(m.frames):5.1f} fps",
            f"capture->action p50 {p50:5.1f} ms  p95 {p95:5.1f} ms",
            f"env {m.rate(m.steps):5.1f} steps/s (target {s.sim.rate / dt:.1f})",
            f"phase {self.phase}  sim {s.sim.sim(s.now):.2f} s",
        ]


def env_title(name: str) -> str:
    """The env's name as the top bar shows it: 'Pendulum  g 9.81', 'CartPole  (gentle)'."""
    spec = envs.get_spec(name)
    return spec.title or spec.name
