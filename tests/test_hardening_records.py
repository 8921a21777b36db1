"""#30 class 6 (and 11's report escaping): report and `eval --list` on damaged JSON. Each file is checked
once against its schema where it comes in (gesture_gym/schema.py): a --results file the user names is
refused in one line (exit 2); a damaged session record or manifest is left out with one line; hostile
names are escaped in the page; long series are thinned."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from gesture_gym import schema
from gesture_gym.cli import main
from gesture_gym.game import journal

REPO = Path(__file__).resolve().parents[1]
Cap = pytest.CaptureFixture[str]


@pytest.fixture(autouse=True)
def _data(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("GESTURE_GYM_DATA", str(tmp_path / "data"))
    return tmp_path / "data"


def _one_line(err: str) -> str:
    lines = [ln for ln in err.strip().splitlines() if ln.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


def _results(turns=None, **extra) -> dict:
    lane = {"owner": "p1", "score": {"return": -10.0, "score": 50.0, "upright_s": 1.0},
            "steps": [{"t": 0.0, "reward": -1.0}, {"t": 0.05, "reward": -2.0}]}
    return {"env": "pendulum", "mode": "solo", "turns": [{"round": 1, "finished": True, "lanes": [lane]}]
            if turns is None else turns, **extra}


def _report(tmp_path: Path, *argv: str) -> int:
    return main(["report", "--out", str(tmp_path / "r.html"), "--scoreboard", str(tmp_path / "s.sqlite3"),
                 *argv])


def _reward(value):
    r = _results()
    r["turns"][0]["lanes"][0]["steps"][0]["reward"] = value
    return r


DAMAGED = {
    "a list": b"[1, 2]",
    "bad UTF-8": b'{"turns": [], "env": "\xff\xfe"}',
    "no turns": json.dumps({"env": "pendulum", "steps": []}).encode(),
    "reward abc": json.dumps(_reward("abc")).encode(),
    "reward 1e308": json.dumps(_reward(1e308)).encode(),
    "a 400-digit time": json.dumps(_reward(0)).replace('"t": 0.0', '"t": ' + "9" * 400).encode(),
    "Infinity": json.dumps(_reward(float("inf"))).encode(),
    "turns not a list": json.dumps(_results(turns={"a": 1})).encode(),
    "lanes of strings": json.dumps(_results(turns=[{"lanes": ["x"]}])).encode(),
    "nested deep": b'{"turns": [], "x": ' + b"[" * 100_000 + b"]" * 100_000 + b"}",
}


@pytest.mark.parametrize("case", DAMAGED)
def test_a_damaged_results_file_is_refused_in_one_line(case: str, tmp_path: Path, capsys: Cap) -> None:
    path = tmp_path / "res.json"
    path.write_bytes(DAMAGED[case])
    assert _report(tmp_path, "--results", str(path)) == 2
    line = _one_line(capsys.readouterr().err)
    assert str(path) in line and "not a results JSON" in line
    assert not (tmp_path / "r.html").exists()


def test_a_good_results_file_is_in_the_page(tmp_path: Path) -> None:
    (tmp_path / "res.json").write_text(json.dumps(_results()))
    assert _report(tmp_path, "--results", str(tmp_path / "res.json")) == 0
    assert "res.json" in (tmp_path / "r.html").read_text()


def _standing(**change) -> dict:
    return {"rank": 1, "name": "ada", "label": "DDPG", "points": 1.0, "wins": 1, "mean": -150.0, "std": 5.0,
            "min": -160.0, "max": -140.0, **change}


@pytest.mark.parametrize("league", [
    {"standings": [{k: v for k, v in _standing().items() if k != "rank"}]},  # KeyError 'rank'
    {"standings": [_standing(mean="abc")]},
    {"standings": [_standing()], "episodes": float("inf")},
    {"standings": [_standing()], "seeds": "1000"},
    {"standings": "all"},
])
def test_a_damaged_session_record_is_left_out_with_one_line(league: dict, tmp_path: Path, capsys: Cap) -> None:
    path = journal.record("league", league)
    (tmp_path / "res.json").write_text(json.dumps(_results()))
    assert _report(tmp_path, "--results", str(tmp_path / "res.json")) == 0
    err = capsys.readouterr().err
    left = [ln for ln in err.splitlines() if "left out" in ln]
    assert len(left) == 1 and path.name in left[0] and "Traceback" not in err
    assert "res.json" in (tmp_path / "r.html").read_text()


def test_an_unreadable_session_record_is_named(tmp_path: Path, capsys: Cap) -> None:
    folder = journal.day_dir()
    folder.mkdir(parents=True)
    (folder / "120000-league.json").write_bytes(b"\xff not json")
    assert _report(tmp_path) == 0
    assert "120000-league.json" in capsys.readouterr().err


def test_hostile_names_and_fields_are_escaped_in_the_page(tmp_path: Path) -> None:
    """The planted bug: table cells written without escaping. A name that is markup stays text."""
    bad = '<script>alert("x")</script>'
    journal.record("league", {"standings": [_standing(name=bad, label="<b>x</b>")], "env": "<i>e</i>",
                              "episodes": 3, "seeds": [1000, 1002], "returns": {bad: [1.0, 2.0]}})
    assert _report(tmp_path) == 0
    html = (tmp_path / "r.html").read_text()
    assert "<script" not in html and "&lt;script&gt;" in html
    assert "<b>x</b>" not in html and "<i>e</i>" not in html


def test_long_series_are_thinned(tmp_path: Path) -> None:
    r = _results()
    r["turns"][0]["lanes"][0]["steps"] = [{"t": i * 0.05, "reward": -1.0} for i in range(200_000)]
    (tmp_path / "big.json").write_text(json.dumps(r))
    assert (tmp_path / "big.json").stat().st_size > 5_000_000
    assert _report(tmp_path, "--results", str(tmp_path / "big.json")) == 0
    assert (tmp_path / "r.html").stat().st_size < 200_000


def test_a_results_file_past_the_read_bound_is_refused(tmp_path: Path, capsys: Cap) -> None:
    path = tmp_path / "huge.json"
    with path.open("wb") as f:
        f.write(b'{"turns": [], "pad": "')
        f.truncate(schema.READ_LIMIT + 10)
    assert _report(tmp_path, "--results", str(path)) == 2
    assert "MB" in _one_line(capsys.readouterr().err)


def _kept(data: Path, name: str, manifest: dict | bytes) -> None:
    folder = data / "agents"
    folder.mkdir(parents=True, exist_ok=True)
    shutil.copy(REPO / "policies" / "pendulum.pt", folder / f"{name}.pt")
    raw = manifest if isinstance(manifest, bytes) else json.dumps(manifest).encode()
    (folder / f"{name}.json").write_bytes(raw)


def test_eval_list_leaves_out_damaged_manifests_with_one_line_each(_data: Path, capsys: Cap) -> None:
    good = json.loads((REPO / "policies" / "pendulum.json").read_text())
    _kept(_data, "good", good)
    _kept(_data, "deep", b'{"format": "gesture-gym-policy", "x": ' + b"[" * 100_000 + b"]" * 100_000 + b"}")
    _kept(_data, "inf", {**good, "training": {"episodes": float("inf")}})
    _kept(_data, "nan", {**good, "evaluation": {"mean": float("nan")}})
    _kept(_data, "envless", {**good, "env": ["pendulum"]})
    assert main(["eval", "--list"]) == 0
    cap = capsys.readouterr()
    assert "good" in cap.out and "nan" not in cap.out.lower() and "Traceback" not in cap.err
    left = [ln for ln in cap.err.splitlines() if "left out" in ln]
    assert sorted(Path(ln.split("left out ")[1].split(":")[0]).stem for ln in left) == \
        ["deep", "envless", "inf", "nan"]


@pytest.mark.parametrize("value,ok", [(1, True), (1.5, True), (True, False), ("1", False),
                                      (float("nan"), False), (10**400, False), (None, False)])
def test_a_number_of_the_schema(value, ok: bool) -> None:
    assert (schema.check(value, schema.NUM) is None) is ok
