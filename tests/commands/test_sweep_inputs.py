"""Sweep inputs (#30 item 7): grid values checked by train's own checks before Ray starts, a
capped run count, damaged sweep.json/done.json and a done.json name leaving its folder refused in
one line, and an --address that does not answer (or answers but is not Ray) given up within seconds."""

from __future__ import annotations

import json
import socket
import threading
import time

import pytest

from gesture_gym.cli import main


def _one_line(capsys) -> str:
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    return err


@pytest.mark.parametrize("grid, says", [
    ("hidden=0x0", "out of range"), ("hidden=-5", "out of range"),
    ("hidden=99999999x99999999", "out of range"), ("hidden=64xa", "not a whole number"),
    ("buffer-size=10", "not a valid run"), ("gamma=1.5", "out of range"),
    ("actor-lr=inf", "not finite"),
])
def test_grid_values_get_trains_checks_before_anything_starts(tmp_path, capsys, grid, says):
    out = tmp_path / "s"
    assert main(["sweep", "--grid", grid, "--out", str(out)]) == 2
    assert says in _one_line(capsys)
    assert not out.exists()


def test_a_grid_beyond_the_cap_is_refused_before_it_is_built(tmp_path, capsys):
    values = ",".join(str(0.001 * i) for i in range(1, 1001))
    t0 = time.perf_counter()
    assert main(["sweep", "--grid", f"noise={values}", "--grid", f"gamma={values}",
                 "--seeds", "10", "--out", str(tmp_path / "s")]) == 2
    assert "10,000,000 runs" in _one_line(capsys)
    assert time.perf_counter() - t0 < 5 and not (tmp_path / "s").exists()


def _finished_sweep(out, done: bytes):
    """An --out whose one run is marked done (as a --resume finds it)."""
    from gesture_gym.commands.sweep import SPEC

    run = out / "default" / "seed0"
    run.mkdir(parents=True)
    (run / "done.json").write_bytes(done)
    plan = {"env": "pendulum", "grid": [], "seeds": 1, "episodes": 2, "eval_episodes": 100,
            "runs": ["default/seed0"]}
    (out / SPEC).write_text(json.dumps(plan))
    return ["sweep", "--seeds", "1", "--episodes", "2", "--out", str(out), "--resume"]


@pytest.mark.parametrize("done, says", [
    (b"{not json", "damaged"), (b'{"name": "../../etc/x"}', "not a file in its folder"),
    (b'{"name": 5}', "not a file in its folder"), (b"[]", "damaged"),
])
def test_damaged_done_json_is_one_line(tmp_path, capsys, done, says):
    pytest.importorskip("ray", reason="the sweep extra is not installed")
    argv = _finished_sweep(tmp_path / "s", done)
    assert main(argv) == 2
    assert says in _one_line(capsys)


@pytest.mark.parametrize("text", ["{oops", "[1, 2]", "\xff"])
def test_damaged_sweep_json_is_one_line(tmp_path, capsys, text):
    out = tmp_path / "s"
    out.mkdir()
    (out / "sweep.json").write_bytes(text.encode("latin-1"))
    assert main(["sweep", "--out", str(out), "--resume"]) == 2
    assert "sweep.json" in _one_line(capsys)


def _closed_port() -> int:
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def _garbage_server() -> tuple[int, socket.socket]:
    """A TCP server that answers every connection with a line of text (not gRPC)."""
    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen()

    def serve() -> None:
        while True:
            try:
                conn, _ = srv.accept()
            except OSError:
                return
            conn.sendall(b"hello, this is not Ray\r\n")
            time.sleep(0.2)
            conn.close()

    threading.Thread(target=serve, daemon=True).start()
    return srv.getsockname()[1], srv


@pytest.mark.parametrize("kind", ["nothing", "garbage", "malformed"])
def test_an_address_that_is_not_ray_is_given_up_within_seconds(tmp_path, capsys, kind):
    pytest.importorskip("ray", reason="the sweep extra is not installed")
    server = None
    if kind == "nothing":
        address = f"127.0.0.1:{_closed_port()}"
    elif kind == "garbage":
        port, server = _garbage_server()
        address = f"127.0.0.1:{port}"
    else:
        address = "not an address"
    out = tmp_path / "s"
    t0 = time.perf_counter()
    try:
        assert main(["sweep", "--seeds", "1", "--episodes", "1", "--address", address,
                     "--out", str(out)]) == 2
    finally:
        if server is not None:
            server.close()
    assert time.perf_counter() - t0 < 10
    err = _one_line(capsys)
    assert "--address" in err
    assert not (out / "sweep.json").exists()  # written only once Ray is up


def test_the_run_count_is_printed_before_ray_starts(tmp_path, capsys, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "ray", None)  # stops right after the count
    assert main(["sweep", "--grid", "noise=0.1,0.2,0.3", "--seeds", "2",
                 "--out", str(tmp_path / "s")]) == 2
    assert "6 runs (6 to run, 0 finished before)" in capsys.readouterr().out


def test_ctrl_c_keeps_the_finished_runs_and_resume_finishes_the_rest(tmp_path):
    """A real SIGINT once the first run's folder is written: exit 130, that run kept; --resume
    runs only the rest."""
    pytest.importorskip("ray", reason="the sweep extra is not installed")
    import signal
    import subprocess
    import sys
    from pathlib import Path

    repo = Path(__file__).resolve().parents[2]
    out = tmp_path / "s"
    argv = ["sweep", "--grid", "noise=0.1,0.2,0.3", "--seeds", "1", "--episodes", "3",
            "--eval-episodes", "1", "--cpus", "1", "--out", str(out)]
    p = subprocess.Popen([sys.executable, "-m", "gesture_gym", *argv], cwd=repo, text=True,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        deadline = time.monotonic() + 240
        while p.poll() is None and not list(out.glob("*/seed0/done.json")):
            assert time.monotonic() < deadline, "no run finished"
            time.sleep(0.1)
        assert p.poll() is None, "the sweep finished before it could be interrupted"
        p.send_signal(signal.SIGINT)
        said, err = p.communicate(timeout=120)
    finally:
        p.kill()
    assert p.returncode == 130, err[-500:]
    assert "--resume" in said and "Traceback" not in err
    kept = len(list(out.glob("*/seed0/done.json")))
    assert 1 <= kept < 3
    r = subprocess.run([sys.executable, "-m", "gesture_gym", *argv, "--resume"], cwd=repo,
                       text=True, capture_output=True, timeout=300)
    assert r.returncode == 0, r.stderr[-500:]
    assert f"{3 - kept} to run now" in r.stdout and len(list(out.glob("*/seed0/done.json"))) == 3


def _grpc_like_server() -> tuple[int, socket.socket]:
    """A TCP server that answers as a gRPC server does at first (an HTTP/2 SETTINGS frame), then
    says nothing: it passes the address probe, and Ray's own client waits on it for minutes."""
    srv = socket.socket()
    srv.bind(("0.0.0.0", 0))  # Ray dials this machine's address, not 127.0.0.1
    srv.listen()

    def serve() -> None:
        while True:
            try:
                conn, _ = srv.accept()
                conn.sendall(b"\x00\x00\x00\x04\x00\x00\x00\x00\x00")
            except OSError:
                return

    threading.Thread(target=serve, daemon=True).start()
    return srv.getsockname()[1], srv


def test_a_grpc_server_that_is_not_ray_gives_one_line_and_nothing_after_it(tmp_path):
    pytest.importorskip("ray", reason="the sweep extra is not installed")
    import subprocess
    import sys

    port, server = _grpc_like_server()
    t0 = time.perf_counter()
    try:
        done = subprocess.run([sys.executable, "-m", "gesture_gym", "sweep", "--seeds", "1",
                               "--episodes", "1", "--address", f"127.0.0.1:{port}",
                               "--out", str(tmp_path / "s")], capture_output=True, text=True,
                              timeout=300)
    finally:
        server.close()
    assert done.returncode == 2
    err = done.stderr.strip().splitlines()
    assert len(err) == 1 and "--address" in err[0], done.stderr  # no Ray C++ warnings around it
    assert time.perf_counter() - t0 < 60  # Ray alone waited about 170 s here
    assert not (tmp_path / "s" / "sweep.json").exists()
