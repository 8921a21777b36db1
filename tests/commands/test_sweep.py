"""Sweeps (#14): the grid, the results table and CSV, the message without Ray, and a real small sweep
on Ray that gives the same runs as the same `train` commands, resumes, and ships best.pt."""

from __future__ import annotations

import csv
import io
import json
import sys

import pytest

from gesture_gym.cli import main
from gesture_gym.errors import UserError
from gesture_gym.sweep.grid import Run, expand, parse_axes
from gesture_gym.sweep.results import RunResult, curves_csv, table


def test_grid_axes_any_train_setting_and_the_bug():
    axes = parse_axes(["noise=0.05,0.1,0.3", "gamma=0.95,0.99", "bug=off,on", "hidden=64x64,32x32"])
    assert axes == {"noise": [0.05, 0.1, 0.3], "gamma": [0.95, 0.99],
                    "truncation_as_terminal": [False, True], "hidden": [(64, 64), (32, 32)]}
    runs = expand("pendulum", {"noise": [0.1, 0.3], "truncation_as_terminal": [False, True]},
                  [0, 1], 50)
    assert len(runs) == 8 and len({r.folder for r in runs}) == 8
    on = next(r for r in runs if r.setting == "noise=0.3 bug=on" and r.seed == 1)
    assert on.argv == ("train", "--env", "pendulum", "--seed", "1", "--episodes", "50",
                       "--noise", "0.3", "--truncation-as-terminal")
    assert on.folder == "noise=0.3_bug=on/seed1"


@pytest.mark.parametrize("item, message", [
    ("colour=1,2", "not a train setting"), ("noise", "NAME=V1,V2"), ("noise=a", "not a number"),
    ("bug=maybe", "not on or off"), ("noise=0.1,0.1", "listed twice"),
])
def test_bad_grid_says_what_to_do(item, message):
    with pytest.raises(UserError, match=message):
        parse_axes([item])


def _result(setting, seed, returns, ev, comp):
    run = Run(setting, (), seed, ())
    n = len(returns)
    return RunResult(run, tuple(returns), tuple(returns), tuple(float(i) for i in range(n)), ev, 1.0,
                     comp, None if comp is None else 5)


def test_table_mean_std_and_time_to_competence_per_setting():
    rs = [_result("a", 0, [1, 2], -150.0, 10.0), _result("a", 1, [1, 2], -250.0, None),
          _result("a", 2, [1, 2], -200.0, 30.0), _result("b", 0, [3, 4], -1000.0, None)]
    a, b = table(rs)
    assert (a.setting, a.seeds, a.mean, a.competent) == ("a", 3, -200.0, 2)
    assert a.std == pytest.approx(40.8248, abs=1e-3)
    assert a.competent_median_s == 30.0  # median of 10, 30 and never
    assert b.competent_median_s is None and "never" in b.markdown()
    rows = list(csv.DictReader(io.StringIO(curves_csv(rs).decode())))
    assert len(rows) == 8 and rows[0]["setting"] == "a" and rows[1]["episode"] == "2"
    assert rows[-1]["eval_mean"] == "-1000.0" and rows[-1]["competent_s"] == ""


def test_without_ray_one_line_says_how_to_get_it(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "ray", None)
    rc = main(["sweep", "--grid", "noise=0.1,0.3", "--out", str(tmp_path / "s")])
    err = capsys.readouterr().err
    assert rc == 2 and 'pip install -e ".[sweep]"' in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "s").exists()


def test_bad_numbers_are_refused_before_ray_starts(tmp_path, capsys):
    assert main(["sweep", "--seeds", "0", "--out", str(tmp_path)]) == 2
    assert "--seeds" in capsys.readouterr().err


def _log_returns(path):
    return [float(r["return"]) for r in csv.DictReader(io.StringIO(path.read_text()))]


def test_a_real_sweep_matches_train_resumes_and_ships_best(tmp_path, capsys):
    pytest.importorskip("ray", reason="the sweep extra is not installed: pip install -e \".[sweep]\"")
    out = tmp_path / "sweep"
    argv = ["sweep", "--env", "pendulum", "--grid", "noise=0.1,0.3", "--seeds", "1",
            "--episodes", "2", "--eval-episodes", "2", "--out", str(out), "--cpus", "2"]
    assert main(argv) == 0
    capsys.readouterr()
    for noise in ("0.1", "0.3"):
        run = out / f"noise={noise}" / "seed0"
        manifest = json.loads((run / "run.json").read_text())
        assert manifest["command"].startswith("gesture-gym train --env pendulum --episodes 2 --seed 0")
        assert str(run) in manifest["command"]
        alone = tmp_path / f"alone{noise}"
        assert main(["train", "--env", "pendulum", "--seed", "0", "--episodes", "2", "--noise", noise,
                     "--eval-episodes", "2", "--out", str(alone)]) == 0
        assert _log_returns(run / "run-log.csv") == _log_returns(alone / "pendulum-log.csv")
        plain = json.loads((alone / "pendulum.json").read_text())
        assert manifest["evaluation"]["returns"] == plain["evaluation"]["returns"]
    rows = list(csv.DictReader(io.StringIO((out / "curves.csv").read_text())))
    assert {r["setting"] for r in rows} == {"noise=0.1", "noise=0.3"} and len(rows) == 4
    assert (out / "curves.png").stat().st_size > 1000
    from gesture_gym.game.opponents import policy_opponent

    assert policy_opponent("pendulum", out / "best.pt").trained_env == "pendulum"
    # --resume: a run whose folder is not marked done runs again, with the same result
    first = _log_returns(out / "noise=0.3" / "seed0" / "run-log.csv")
    (out / "noise=0.3" / "seed0" / "done.json").unlink()
    assert main(argv) == 2  # the folder holds a sweep: --resume is needed
    assert main([*argv, "--resume"]) == 0
    said = capsys.readouterr().out
    assert "1 to run now" in said and "1 kept from before" in said
    assert _log_returns(out / "noise=0.3" / "seed0" / "run-log.csv") == first
    assert main([*argv[:-2], "--cpus", "1", "--resume", "--seeds", "2"]) == 2  # another grid
