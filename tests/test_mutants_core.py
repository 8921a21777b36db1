"""What the core group's mutation run left (bench/mutation.py --group core): a picture or a video
checked whole before it gets its name, the scoreboard's fallback board, leagues and day, an env
closed under a live window, the rate limit's edges, the mapper's refusals and openness on a wide
image, an episode cut by its time limit, CartPole drawn in human mode."""

from __future__ import annotations

import math
import os
import re
import sqlite3
import tempfile
import time
from pathlib import Path

import cv2
import numpy as np
import pygame
import pytest

from gesture_gym import atomic
from gesture_gym.agents.ddpg import DDPGConfig
from gesture_gym.control import geometry
from gesture_gym.control.mapper import GestureMapper, MapperConfig, clip_action
from gesture_gym.envs import close_under_window as close_env
from gesture_gym.envs.cartpole_continuous import ContinuousCartPoleEnv
from gesture_gym.errors import UserError
from gesture_gym.game.arena import Arena
from gesture_gym.game.scoreboard import LEAGUE_COLUMNS, Entry, Scoreboard

LOST = ("could not be written completely: the disk may be full or the folder not writable; free some "
        "space and run it again (nothing was left under that name)")


def whole(message: str) -> str:
    return "^" + re.escape(message) + "$"


# --- atomic.check_image: the last bytes of a PNG or JPEG, by the user's name or else the temp's

def _image(ext: str) -> bytes:
    picture = np.zeros((24, 32, 3), np.uint8)
    picture[4:20, 6:26] = (40, 180, 250)
    ok, data = cv2.imencode(ext, picture)
    assert ok
    return data.tobytes()


@pytest.mark.parametrize(("name", "ext"), [("shot.png", ".png"), ("SHOT.PNG", ".png"),
                                           ("photo.jpg", ".jpg"), ("PHOTO.JPG", ".jpg"),
                                           ("photo.jpeg", ".jpg")])
def test_a_picture_is_kept_whole_or_not_at_all(tmp_path: Path, name: str, ext: str) -> None:
    path, data = tmp_path / name, _image(ext)
    with atomic.atomic_path(path) as tmp:  # the temporary gets the user's suffix, as the game's does
        tmp.write_bytes(data)
        atomic.check_image(tmp, path)
    assert path.read_bytes() == data
    path.unlink()
    for cut in (1, len(data) // 2):
        with pytest.raises(UserError, match=whole(f"{path} {LOST}")), atomic.atomic_path(path) as tmp:
            tmp.write_bytes(data[:-cut])
            atomic.check_image(tmp, path)
        assert list(tmp_path.iterdir()) == []  # neither the picture nor a temporary


def test_a_png_saved_under_another_name_is_checked_by_its_temporary(tmp_path: Path) -> None:
    """The summary, the curves and the round plots are PNGs whatever the name: suffix=".png"."""
    data = _image(".png")
    for name in ("summary", "curve.out"):
        path = tmp_path / name
        with atomic.atomic_path(path, suffix=".png") as tmp:
            tmp.write_bytes(data)
            atomic.check_image(tmp, path)
        assert path.read_bytes() == data
        with pytest.raises(UserError, match=whole(f"{path} {LOST}")), \
                atomic.atomic_path(path, suffix=".png") as tmp:
            tmp.write_bytes(data[:-3])
            atomic.check_image(tmp, path)
        assert path.read_bytes() == data  # the old one kept


def test_a_format_without_a_known_end_is_not_judged(tmp_path: Path) -> None:
    path = tmp_path / "shot.bmp"  # a screenshot in another format pygame writes: nothing to check
    with atomic.atomic_path(path) as tmp:
        tmp.write_bytes(b"BM" + bytes(100))
        atomic.check_image(tmp, path)
    assert path.stat().st_size == 102


# --- atomic.check_video: every frame written must decode

def _video(path: Path, frames: int) -> None:
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), 10.0, (32, 24))
    assert writer.isOpened()
    for i in range(frames):
        writer.write(np.full((24, 32, 3), 20 * i, np.uint8))
    writer.release()


def test_a_video_must_decode_every_frame_written(tmp_path: Path) -> None:
    tmp, path = tmp_path / ".replay.mp4.tmp.mp4", tmp_path / "replay.mp4"
    _video(tmp, 5)
    atomic.check_video(tmp, 5, path)  # all five there
    atomic.check_video(tmp, 4, path)
    message = (f"{path} could not be written completely (5 of 6 frames readable): the disk may be full "
               "or the folder not writable; free some space and run it again (nothing was left under "
               "that name)")
    with pytest.raises(UserError, match=whole(message)):
        atomic.check_video(tmp, 6, path)
    tmp.write_bytes(tmp.read_bytes()[:200])  # cut by a full disk: no frame decodes
    with pytest.raises(UserError, match=r"\(0 of 5 frames readable\)"):
        atomic.check_video(tmp, 5, path)


def test_reading_the_umask_leaves_it_as_it_was() -> None:
    before = os.umask(0o027)
    try:
        assert atomic._umask() == 0o027
        assert os.umask(0o027) == 0o027  # unchanged: files made afterwards keep their permissions
    finally:
        os.umask(before)


# --- the scoreboard: a fallback board named by its time, in the data folder, else the temp folder

ENTRY = Entry("Ada", "pendulum", "versus", 3, 0, 1.0, -300.0, 80.0, 12.0, "won", created=100.0)
STAMP = "20261215-090000"


@pytest.fixture
def folders(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> dict[str, Path]:
    """A data folder not yet made (two levels down), a temp folder, and a fixed clock for names."""
    data, temp = tmp_path / "home" / "share" / "data", tmp_path / "tmp"
    temp.mkdir()
    monkeypatch.setenv("GESTURE_GYM_DATA", str(data))
    monkeypatch.setattr(tempfile, "tempdir", str(temp))
    monkeypatch.setattr(time, "strftime", lambda fmt, *a: STAMP if fmt == "%Y%m%d-%H%M%S" else fmt)
    monkeypatch.chdir(tmp_path)
    return {"data": data, "temp": temp, "board": tmp_path / "board"}


def _unsaved(folder: Path, n: int | None = None) -> Path:
    tail = "" if n is None else f"-{n}"
    return folder / f"scoreboard-unsaved-{STAMP}-{os.getpid()}{tail}.sqlite3"


def _names(board: Scoreboard) -> list[str]:
    return [e.name for e in board.top("pendulum")]


def test_a_folder_as_the_board_sends_the_scores_to_a_new_board_in_the_data_folder(
        folders: dict[str, Path], capsys: pytest.CaptureFixture[str]) -> None:
    folders["board"].mkdir()
    board = Scoreboard(folders["board"])
    fallback = _unsaved(folders["data"])  # the data folder made, parents and all
    assert board.fallback == fallback
    note = (f"scoreboard {folders['board']} cannot be used (it is not a file): this session's scores "
            f"go to {fallback}")
    assert board.note == note and capsys.readouterr().err == f"gesture-gym: {note}\n"
    board.add(ENTRY)
    board.close()
    assert _names(Scoreboard(fallback)) == ["Ada"]


@pytest.mark.parametrize("taken", [1, 2])
def test_a_fallback_name_taken_gets_the_next_number(folders: dict[str, Path], taken: int) -> None:
    folders["data"].mkdir(parents=True)  # the data folder already there
    names = [_unsaved(folders["data"])] + [_unsaved(folders["data"], n) for n in range(2, taken + 1)]
    for name in names:
        name.write_text("another session's")
    folders["board"].mkdir()
    board = Scoreboard(folders["board"])
    assert board.fallback == _unsaved(folders["data"], taken + 1)
    board.add(ENTRY)
    assert _names(board) == ["Ada"]
    assert all(name.read_text() == "another session's" for name in names)


def test_without_a_data_folder_the_fallback_is_in_the_temp_folder(folders: dict[str, Path],
                                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    blocked = folders["temp"].parent / "not-a-folder"
    blocked.write_text("a file where the data folder would be")
    monkeypatch.setenv("GESTURE_GYM_DATA", str(blocked))
    folders["board"].mkdir()
    board = Scoreboard(folders["board"])
    assert board.fallback == _unsaved(folders["temp"])
    board.add(ENTRY)
    assert _names(board) == ["Ada"] and blocked.read_text().startswith("a file")


def test_with_no_folder_at_all_the_scores_are_kept_in_memory(folders: dict[str, Path],
                                                              monkeypatch: pytest.MonkeyPatch) -> None:
    blocked = folders["temp"].parent / "not-a-folder"
    blocked.write_text("x")
    monkeypatch.setenv("GESTURE_GYM_DATA", str(blocked / "data"))
    monkeypatch.setattr(tempfile, "tempdir", str(blocked / "tmp"))
    folders["board"].mkdir()
    before = sorted(folders["temp"].parent.iterdir())
    board = Scoreboard(folders["board"])
    assert board.fallback is None
    assert board.note == (f"scoreboard {folders['board']} cannot be used (it is not a file) and no "
                          "folder takes a new one: scores are kept until the game closes")
    board.add_many([ENTRY, ENTRY])
    assert board.count() == 2
    assert sorted(folders["temp"].parent.iterdir()) == before  # no file made anywhere


def test_a_board_in_new_folders_is_made_there(tmp_path: Path) -> None:
    path = tmp_path / "class" / "2026" / "board.sqlite3"
    board = Scoreboard(path)
    assert board.fallback is None and board.note == "" and path.is_file()


def test_a_board_under_a_file_names_why_it_cannot_be_used(folders: dict[str, Path]) -> None:
    (folders["temp"].parent / "notes.txt").write_text("mine")
    path = folders["temp"].parent / "notes.txt" / "board.sqlite3"
    board = Scoreboard(path)
    assert board.note == (f"scoreboard {path} cannot be used (File exists): this session's scores go "
                          f"to {_unsaved(folders['data'])}")


def test_a_board_locked_while_opening_names_the_lock(folders: dict[str, Path]) -> None:
    path = folders["temp"].parent / "locked.sqlite3"
    other = sqlite3.connect(path, isolation_level=None)
    other.execute("CREATE TABLE t (x)")
    other.execute("BEGIN EXCLUSIVE")  # another program holds the file (no WAL: it cannot be read)
    try:
        board = Scoreboard(path, timeout=0.1)
        assert board.note == (f"scoreboard {path} cannot be used (database is locked): this session's "
                              f"scores go to {_unsaved(folders['data'])}")
        board.add(ENTRY)
        assert board.count() == 1
    finally:
        other.execute("ROLLBACK")
        other.close()


def test_a_board_locked_at_the_match_end_falls_back_once(folders: dict[str, Path]) -> None:
    path = folders["temp"].parent / "scores.sqlite3"
    board = Scoreboard(path, timeout=0.1)
    assert board.fallback is None
    other = sqlite3.connect(path, isolation_level=None)
    other.execute("BEGIN IMMEDIATE")
    try:
        board.add(ENTRY)
        assert board.fallback == _unsaved(folders["data"])
        assert board.note == (f"scoreboard {path} cannot be used (database is locked): this session's "
                              f"scores go to {board.fallback}")
        board.add(ENTRY)  # the rest of the session goes to the fallback as well
        assert board.count() == 2
    finally:
        other.execute("ROLLBACK")
        other.close()


def test_a_damaged_board_that_cannot_be_moved_aside_is_left_as_it_is(
        folders: dict[str, Path], monkeypatch: pytest.MonkeyPatch) -> None:
    path = folders["temp"].parent / "board.sqlite3"
    path.write_bytes(b"not a database, a student's notes " * 50)
    monkeypatch.setattr(time, "time", lambda: 1_800_000_000.0)
    aside = path.with_name(f"{path.name}.damaged-1800000000")
    aside.mkdir()
    (aside / "keep").write_text("in the way")  # the damaged file's new name is taken
    board = Scoreboard(path)
    assert board.note.startswith(f"scoreboard {path} cannot be used (it is damaged and could not be "
                                 "moved aside: ")
    assert board.fallback == _unsaved(folders["data"])
    assert path.read_bytes().startswith(b"not a database")


def test_a_damaged_board_with_stale_journal_files_gives_a_whole_new_board(tmp_path: Path) -> None:
    path = tmp_path / "board.sqlite3"
    path.write_bytes(b"not a database " * 100)
    for extra in ("-wal", "-shm"):
        Path(f"{path}{extra}").write_bytes(b"STALE" * 2000)
    board = Scoreboard(path)
    assert "damaged" in board.note
    board.add(ENTRY)
    board.close()
    for extra in ("-wal", "-shm"):
        stale = Path(f"{path}{extra}")
        assert not stale.exists() or b"STALE" not in stale.read_bytes()
    assert _names(Scoreboard(path)) == ["Ada"]


# --- the scoreboard's leagues and the day's entries

def _standing(league: float, rank: int, name: str, env: str = "pendulum") -> dict:
    return {"league": league, "env": env, "episodes": 3, "seed": 7, "rank": rank, "name": name,
            "agent": f"{name}.pt", "points": 6.0 - rank, "wins": 3 - rank, "mean": -150.0 * rank,
            "std": 10.0 + rank}


def test_leagues_come_back_oldest_first_each_by_rank(tmp_path: Path) -> None:
    board = Scoreboard(tmp_path / "b.sqlite3")
    later = [_standing(2000.0, 2, "bo"), _standing(2000.0, 1, "ada"), _standing(2000.0, 2, "cy")]
    board.add_league(later)
    board.add_league([_standing(1000.0, 1, "di"), _standing(1000.0, 2, "ed")])
    board.add_league([_standing(1500.0, 1, "fay", env="cartpole")])
    board.close()
    board = Scoreboard(tmp_path / "b.sqlite3")
    kept = board.leagues()
    assert [[r["name"] for r in lg] for lg in kept] == [["di", "ed"], ["fay"], ["ada", "bo", "cy"]]
    assert kept[2][0] == later[1] and kept[1][0]["env"] == "cartpole"
    assert [r["name"] for lg in board.leagues(since=1500.0) for r in lg] == ["fay", "ada", "bo", "cy"]
    assert board.leagues(since=2000.5) == []
    created = board._db.execute("SELECT created FROM league").fetchall()
    assert all(abs(c - time.time()) < 600 for (c,) in created)  # when it was kept
    assert set(kept[0][0]) == set(LEAGUE_COLUMNS)


def test_a_league_of_one_env_is_one_league_per_start(tmp_path: Path) -> None:
    board = Scoreboard(tmp_path / "b.sqlite3")
    board.add_league([_standing(10.0, 1, "a"), _standing(10.0, 2, "b")])
    board.add_league([_standing(20.0, 1, "c")])
    assert [len(lg) for lg in board.leagues()] == [2, 1]


def test_the_days_entries_oldest_first(tmp_path: Path) -> None:
    board = Scoreboard(tmp_path / "b.sqlite3")
    e = [Entry(n, "pendulum", "solo", 1, 0, 1.0, -100.0, 50.0, 3.0, "-", created=c)
         for n, c in [("late", 300.0), ("early", 100.0), ("tie1", 200.0), ("tie2", 200.0), ("old", 50.0)]]
    board.add_many(e)
    assert [x.name for x in board.since(100.0)] == ["early", "tie1", "tie2", "late"]
    assert board.since(100.0)[0] == e[1]
    assert board.since(301.0) == []


# --- the arena: an env closed under the game's window, overrides, an episode cut by time

def test_closing_an_env_that_drew_leaves_the_window_open() -> None:
    pygame.init()
    try:
        window = pygame.display.set_mode((80, 60))
        for name in ("pendulum", "cartpole", "cstr"):  # classic envs have a screen; the CSTR has not
            arena = Arena(name)
            assert arena.render().ndim == 3
            arena.close()
            assert pygame.display.get_init() and pygame.display.get_surface() is window
        env = ContinuousCartPoleEnv(render_mode="rgb_array")
        env.reset(seed=0)
        env.render()
        close_env(env)
        assert env.screen is None and pygame.display.get_surface() is window
    finally:
        pygame.quit()


def test_an_arena_passes_its_overrides_to_the_env() -> None:
    arena = Arena("pendulum", overrides={"g": 3.5})
    assert arena.env.unwrapped.g == 3.5
    assert Arena("pendulum").env.unwrapped.g == 9.81
    arena.close()


def test_an_episode_cut_by_its_time_limit_says_truncated() -> None:
    arena = Arena("pendulum", seed=3)
    ended = [arena.step(np.zeros(1, np.float32))[1] for _ in range(200)]
    assert ended == [False] * 199 + [True]
    first = arena.episodes[0].as_dict()
    assert first["truncated"] is True and first["terminated"] is False and first["steps"] == 200
    assert arena.episode.seed == 4 and arena.episode.steps == 0
    arena.close()


# --- the rate limit's edges, the mapper's refusals, openness on a wide image

def test_a_rate_limit_of_zero_holds_and_a_slow_one_moves_slowly() -> None:
    np.testing.assert_allclose(clip_action(0.9, -1.0, 1.0, last=0.2, max_rate=0.0, dt=0.1), 0.2)
    np.testing.assert_allclose(clip_action(0.9, -1.0, 1.0, last=0.2, max_rate=0.5, dt=0.1), 0.25)
    np.testing.assert_allclose(clip_action(np.array([-2.0]), np.array([-2.0]), np.array([2.0]),
                                           last=np.array([0.0]), max_rate=0.5, dt=0.2), [-0.2])
    with pytest.raises(ValueError, match=whole("max rate must be a number >= 0 per second, got -1.0")):
        clip_action(0.5, -1.0, 1.0, last=0.0, max_rate=-1.0, dt=0.1)


@pytest.mark.parametrize(("last", "expected"), [(5.0, 1.9), (-7.0, -1.9)])
def test_a_last_action_outside_the_space_is_counted_from_its_edge(last: float, expected: float) -> None:
    # a step of 0.1: from the edge (2 or -2), not from the last action given
    got = clip_action(-expected * 10, -2.0, 2.0, last=last, max_rate=0.1, dt=0.5)
    np.testing.assert_allclose(got, expected, rtol=1e-6)


@pytest.mark.parametrize("shape", [(21,), (63,), (20, 3), (21, 1), (1, 21, 3)])
def test_the_mapper_refuses_a_wrong_shape_even_when_it_holds_nan(shape: tuple[int, ...]) -> None:
    mapper = GestureMapper(-2.0, 2.0)
    for fill in (0.5, np.nan):
        with pytest.raises(ValueError, match=whole(f"landmarks must be a (21, 2|3) array, got shape {shape}")):
            mapper.update(0.0, np.full(shape, fill))


def test_openness_follows_the_image_aspect() -> None:
    hand = geometry.synthetic_hand(roll_rad=0.8, open_=0.6)
    wide = GestureMapper(-1.0, 1.0, MapperConfig(mapping="openness", aspect=16 / 9))
    assert wide.feature(hand) == pytest.approx(geometry.openness(hand, 16 / 9))
    assert abs(geometry.openness(hand, 16 / 9) - geometry.openness(hand, 1.0)) > 0.01


# --- CartPole in human mode draws every step, as Gymnasium's does; rgb_array draws on render()

def test_cartpole_draws_each_step_in_human_mode_only() -> None:
    try:
        for mode, draws in (("human", 3), ("rgb_array", 0)):
            env = ContinuousCartPoleEnv(render_mode=mode)
            env.reset(seed=0)
            drawn = []
            draw = env.render
            env.render = lambda draw=draw, drawn=drawn: drawn.append(1) or draw()  # type: ignore[method-assign]
            for _ in range(3):
                env.step(np.array([0.3], np.float32))
            assert len(drawn) == draws, mode
            if mode == "human":
                assert pygame.display.get_surface() is not None
            env.close()
    finally:
        pygame.quit()


# --- DDPG's settings: an infinite learning rate, noise or final noise is refused by its name

@pytest.mark.parametrize("name", ["actor_lr", "critic_lr", "noise", "noise_final"])
def test_an_infinite_ddpg_setting_is_refused_by_its_name(name: str) -> None:
    with pytest.raises(ValueError, match=whole(f"invalid DDPG setting(s): {name}")):
        DDPGConfig(**{name: math.inf})
    assert getattr(DDPGConfig(**{name: 1e6}), name) == 1e6  # large is allowed
