"""Tests of gesture_gym/commands/train.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import fcntl
import hashlib
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import torch

from gesture_gym.agents.train import Trainer
from gesture_gym.cli import main

# Hardening: #10's faults in `train`, `eval` and `cameras`: each
# refused with one line and exit 2, before work.


QUICK = ["--hidden", "16", "--batch-size", "16", "--eval-episodes", "1"]  # seconds, not minutes


SETPRIV = ["setpriv", "--inh-caps=-dac_override,-dac_read_search",
           "--bounding-set=-dac_override,-dac_read_search"]


def _cli(*argv: str, cwd: Path, prefix: tuple[str, ...] = ()) -> subprocess.CompletedProcess:
    return subprocess.run([*prefix, sys.executable, "-m", "gesture_gym", *argv], cwd=cwd, text=True,
                          capture_output=True, timeout=300, env={**os.environ, "PYTHONUNBUFFERED": "1"})


def _one_line(err: str) -> str:
    """The one error line (progress lines aside), asserting there is nothing else."""
    lines = [ln for ln in err.strip().splitlines() if ln.strip() and not ln.startswith("episode ")]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


def _need_root_tool(tool: str) -> None:
    if os.geteuid() != 0 or shutil.which(tool) is None:
        pytest.skip(f"needs root and {tool} to cause the fault (CI runs as root)")


def _policy_sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


_PROCS: list[subprocess.Popen] = []


@pytest.fixture(autouse=True)
def _no_stray_trainings():
    """Kill what a test started if it failed before its process ended."""
    yield
    while _PROCS:
        proc = _PROCS.pop()
        if proc.poll() is None:
            proc.kill()
            proc.wait(timeout=30)


def _train_proc(out: str, cwd: Path, *extra: str) -> subprocess.Popen:
    proc = subprocess.Popen([sys.executable, "-m", "gesture_gym", "train", "--out", out, *extra],
                            cwd=cwd, text=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            env={**os.environ, "PYTHONUNBUFFERED": "1", "SDL_VIDEODRIVER": "dummy"})
    _PROCS.append(proc)
    return proc


def _wait_for(proc: subprocess.Popen, text: str, timeout: float = 120) -> None:
    deadline = time.monotonic() + timeout
    assert proc.stderr is not None
    while time.monotonic() < deadline:
        line = proc.stderr.readline()
        if text in line:
            return
        if not line and proc.poll() is not None:
            break
    proc.kill()
    pytest.fail(f"never saw {text!r}")


SIGNALLED_RUN = ["--episodes", "5", "--checkpoint-every", "100", *QUICK]


@pytest.fixture(scope="module")
def straight(tmp_path_factory: pytest.TempPathFactory) -> dict[str, torch.Tensor]:
    """The policy of the run below, uninterrupted."""
    out = tmp_path_factory.mktemp("straight")
    assert main(["train", *SIGNALLED_RUN, "--out", str(out)]) == 0
    return torch.load(out / "pendulum.pt", weights_only=True)


@pytest.mark.hardening
@pytest.mark.parametrize("argv, flag", [
    (["train", "--seed", "-1"], "--seed"),
    (["train", "--seed", str(2**64)], "--seed"),
    (["train", "--actor-lr", "inf"], "--actor-lr"),
    (["train", "--critic-lr", "nan"], "--critic-lr"),
    (["train", "--gamma", "1.5"], "--gamma"),
    (["train", "--watch", "--watch-speed", "0"], "--watch-speed"),
    (["train", "--keep-best", "-1"], "--keep-best"),
    (["train", "--eval-seed", "-3"], "--eval-seed"),
    (["train", "--hidden", "16", "0"], "--hidden"),
    (["eval", "--shipped", "pendulum", "--seed", "-5"], "--seed"),
    (["eval", "--shipped", "pendulum", "--episodes", "0"], "--episodes"),
    (["cameras", "--max-index", "-1"], "--max-index"),
    (["replay", "clip.mp4", "--gain", "nan"], "--gain"),
    (["replay", "clip.mp4", "--dead-zone", "1"], "--dead-zone"),
    (["replay", "clip.mp4", "--calibrate", "inf"], "--calibrate"),
])
def test_numeric_flags_are_refused_at_parse_time(argv: list[str], flag: str, tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    """Class 4 (and 7's inf learning rate): range and finiteness, one line, exit 2, nothing made."""
    if argv[0] == "train":
        argv = [*argv, "--episodes", "1", *QUICK, "--out", str(tmp_path / "run")]
    assert main(argv) == 2
    line = _one_line(capsys.readouterr().err)
    assert flag in line
    assert not (tmp_path / "run").exists()


@pytest.mark.hardening
def test_buffer_below_batch_and_a_path_name_are_refused(tmp_path: Path,
                                                         capsys: pytest.CaptureFixture[str]) -> None:
    """Class 11: --buffer-size below --batch-size; --name reaching outside --out."""
    out = tmp_path / "run"
    assert main(["train", "--buffer-size", "8", "--episodes", "1", *QUICK, "--out", str(out)]) == 2
    assert "--buffer-size" in _one_line(capsys.readouterr().err)
    assert main(["train", "--name", "../../x", "--episodes", "1", *QUICK, "--out", str(out)]) == 2
    assert "--name" in _one_line(capsys.readouterr().err)
    assert not out.exists() and not list(tmp_path.rglob("x*"))


@pytest.mark.hardening
def test_out_at_a_file_is_refused_before_training(tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    """Class 4: --out at a file: one line, the file untouched."""
    f = tmp_path / "notes.txt"
    f.write_text("mine")
    assert main(["train", "--episodes", "1", *QUICK, "--out", str(f)]) == 2
    assert "is a file" in _one_line(capsys.readouterr().err)
    assert f.read_text() == "mine"


@pytest.mark.hardening
def test_out_in_a_read_only_folder_is_refused_before_training(tmp_path: Path) -> None:
    """Class 4: a folder the user cannot write is found before any episode runs."""
    _need_root_tool("setpriv")
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    r = _cli("train", "--episodes", "50", *QUICK, "--out", "ro/run", cwd=tmp_path, prefix=SETPRIV)
    assert r.returncode == 2
    line = _one_line(r.stderr)
    assert "ro/run" in line and "episode 1" not in r.stderr
    assert list(ro.iterdir()) == []


@pytest.mark.hardening
def test_a_full_disk_ends_in_one_line_and_leaves_nothing_half_written(tmp_path: Path) -> None:
    """Class 2: no space for the checkpoint: one line naming it, exit 2, no partial or temp file."""
    _need_root_tool("unshare")
    disk = tmp_path / "disk"
    disk.mkdir()
    script = (f"mount -t tmpfs -o size=64k tmpfs {disk} && cd {tmp_path} && "
              f"{sys.executable} -m gesture_gym train --episodes 1 --eval-episodes 1 --out disk/run; "
              f"echo rc=$?; ls -A disk/run 2>/dev/null")
    r = subprocess.run(["unshare", "-m", "sh", "-c", script], text=True, capture_output=True,
                       timeout=300)
    if "rc=" not in r.stdout:
        pytest.skip(f"cannot mount a tmpfs here: {r.stderr.strip()}")
    assert "rc=2" in r.stdout
    line = _one_line(r.stderr)
    assert "No space left" in line and "disk/run/pendulum" in line
    left = r.stdout.split("rc=2", 1)[1].split()
    assert not any(name.startswith(".pendulum") for name in left), left  # no temp files


@pytest.mark.hardening
def test_non_finite_training_stops_and_keeps_the_last_finite_checkpoint(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Class 7: weights that overflow (a run blown up to 1e30) stop with one line, exit 2; the
    checkpoint stays finite at the last whole episode and the policy is not overwritten."""
    assert main(["train", "--episodes", "1", *QUICK, "--out", str(tmp_path)]) == 0
    ckpt = tmp_path / "pendulum.ckpt"
    state = torch.load(ckpt, weights_only=True)
    for key in state["agent"]["critic"]:
        state["agent"]["critic"][key] = state["agent"]["critic"][key] * 1e30
    torch.save(state, ckpt)
    before = _policy_sha(tmp_path / "pendulum.pt")
    capsys.readouterr()
    assert main(["train", "--out", str(tmp_path), "--resume", "--episodes", "3"]) == 2
    line = _one_line(capsys.readouterr().err)
    assert "non-finite" in line and "pendulum.ckpt" in line
    assert _policy_sha(tmp_path / "pendulum.pt") == before
    kept = Trainer.from_checkpoint(ckpt)
    assert kept.episode == 1 and kept.agent_finite()


@pytest.mark.hardening
def test_force_moves_the_old_run_aside_before_it_starts(tmp_path: Path) -> None:
    """Class 8: a killed `--force` does not leave the old complete policy beside the new run."""
    assert main(["train", "--episodes", "1", *QUICK, "--out", str(tmp_path)]) == 0
    old = _policy_sha(tmp_path / "pendulum.pt")
    proc = _train_proc(".", tmp_path, "--force", "--episodes", "10", "--checkpoint-every", "1",
                       *QUICK)
    _wait_for(proc, "episode 1/10")
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    assert not (tmp_path / "pendulum.pt").exists() and not (tmp_path / "pendulum.json").exists()
    (aside,) = tmp_path.glob("pendulum.old-*")
    assert _policy_sha(aside / "pendulum.pt") == old and (aside / "pendulum.json").is_file()


@pytest.mark.hardening
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_mid_episode_then_resume_gives_the_uninterrupted_policy(
        sig: signal.Signals, tmp_path: Path, straight: dict[str, torch.Tensor]) -> None:
    """Classes 9 and 11: Ctrl-C or SIGTERM saves like Ctrl-C did, and resuming is exact."""
    proc = _train_proc("cut", tmp_path, *SIGNALLED_RUN)
    _wait_for(proc, "episode 1/5")
    time.sleep(0.08)  # into episode 2 (about 0.2 s long)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == (130 if sig == signal.SIGINT else 143), err
    assert (tmp_path / "cut" / "pendulum.ckpt").is_file()
    if Trainer.from_checkpoint(tmp_path / "cut" / "pendulum.ckpt").done:
        pytest.skip("the signal came after the last episode: nothing was interrupted")
    assert main(["train", "--out", str(tmp_path / "cut"), "--resume", "--eval-episodes", "1"]) == 0
    b = torch.load(tmp_path / "cut" / "pendulum.pt", weights_only=True)
    assert all(torch.equal(straight[k], b[k]) for k in straight)


@pytest.mark.hardening
def test_sigterm_stops_a_watched_training_as_ctrl_c_does(tmp_path: Path) -> None:
    """Class 9: with a pygame window up, SIGTERM still stops training promptly and saves."""
    proc = _train_proc("run", tmp_path, "--watch", "--render-every", "1", "--episodes", "10",
                       *QUICK)
    _wait_for(proc, "episode 1/10")
    t0 = time.monotonic()
    proc.send_signal(signal.SIGTERM)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    assert time.monotonic() - t0 < 30
    assert "stopped pendulum" in out and (tmp_path / "run" / "pendulum.ckpt").is_file()


@pytest.mark.hardening
def test_two_trainings_cannot_share_an_out_folder(tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    """Class 11: a running training holds a lock on --out; a second one is refused."""
    proc = _train_proc(".", tmp_path, "--episodes", "40", *QUICK)
    _wait_for(proc, "episode 4/40")
    try:
        assert main(["train", "--episodes", "1", *QUICK, "--out", str(tmp_path), "--name", "b"]) == 2
        assert "another training" in _one_line(capsys.readouterr().err)
    finally:
        proc.kill()
        proc.wait(timeout=30)
    with open(tmp_path / ".gesture-gym-train.lock", "a+") as f:  # kill -9 leaves no stale lock
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)


@pytest.mark.hardening
def test_a_failed_run_leaves_no_empty_folder(tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    """Class 11: a run refused after --out was created removes the folders it made."""
    out = tmp_path / "new" / "sub"
    assert main(["train", "--env", "cartpole-discrete", "--out", str(out)]) == 2
    assert "continuous" in _one_line(capsys.readouterr().err)
    assert not (tmp_path / "new").exists()


@pytest.mark.hardening
def test_resume_with_fewer_episodes_than_done_is_refused(tmp_path: Path,
                                                        capsys: pytest.CaptureFixture[str]) -> None:
    """Class 11: a finished 2-episode run resumed with --episodes 1 must not claim 1."""
    assert main(["train", "--episodes", "2", *QUICK, "--out", str(tmp_path)]) == 0
    before = _policy_sha(tmp_path / "pendulum.pt")
    capsys.readouterr()
    assert main(["train", "--out", str(tmp_path), "--resume", "--episodes", "1"]) == 2
    assert "2 episodes" in _one_line(capsys.readouterr().err)
    assert _policy_sha(tmp_path / "pendulum.pt") == before
