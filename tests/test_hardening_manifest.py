"""#10 class 3: a policy manifest names an env only from the app's list; nothing read from it reaches
`gym.make` unchecked (Gymnasium imports the `module:` part of an env id)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from gesture_gym.agents.ddpg import DDPGConfig
from gesture_gym.agents.policy import load_policy, save_policy
from gesture_gym.agents.train import Trainer
from gesture_gym.errors import UserError

EVIL = "from pathlib import Path\nPath(__file__).with_name('IMPORTED').write_text('ran')\n"


@pytest.fixture(scope="module")
def policy_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    trainer = Trainer("pendulum", DDPGConfig(hidden=(8,), batch_size=8, episodes=1), seed=0)
    list(trainer.run())
    path = tmp_path_factory.mktemp("policy") / "pendulum.pt"
    save_policy(path, trainer.agent.actor_state_dict(), trainer.manifest())
    return path


def _tampered(src: Path, folder: Path, **env: object) -> Path:
    dst = folder / src.name
    dst.write_bytes(src.read_bytes())
    manifest = json.loads(src.with_suffix(".json").read_text())
    manifest["env"].update(env)
    dst.with_suffix(".json").write_text(json.dumps(manifest))
    return dst


def test_an_env_id_naming_a_module_is_refused_and_never_imported(policy_file: Path,
                                                                  tmp_path: Path) -> None:
    """`python -m gesture_gym eval` from a folder holding evilmod.py: refused, one line, exit 2, not run."""
    (tmp_path / "evilmod.py").write_text(EVIL)
    path = _tampered(policy_file, tmp_path, id="evilmod:Pendulum-v1")
    r = subprocess.run([sys.executable, "-m", "gesture_gym", "eval", "--policy", path.name, "--episodes", "1"],
                       cwd=tmp_path, text=True, capture_output=True, timeout=120)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and "does not offer" in r.stderr
    assert not (tmp_path / "IMPORTED").exists()


@pytest.mark.parametrize("env, words", [
    ({"kwargs": {"g": "9.81"}}, ("g", "'9.81'")),
    ({"kwargs": {"g": True}}, ("g",)),
    ({"kwargs": {"g": [1, 2]}}, ("g",)),
    ({"kwargs": {"gravity_of_mars": 3.7}}, ("no parameter", "gravity_of_mars")),
    ({"kwargs": "g=1"}, ("object",)),
    ({"name": "pendulum-evil"}, ("pendulum-evil",)),
    ({"name": "cartpole"}, ("id",)),  # a known name with another env's id
])
def test_manifest_env_kwargs_are_checked_against_the_env(policy_file: Path, tmp_path: Path,
                                                         env: dict, words: tuple[str, ...]) -> None:
    """Kwargs of the wrong type or not in the env's signature, or an env not ours: one line."""
    path = _tampered(policy_file, tmp_path, **env)
    with pytest.raises(UserError) as info:
        load_policy(path)
    msg = str(info.value)
    assert "\n" not in msg and all(w in msg for w in words), msg


def test_a_manifest_with_right_kwargs_still_loads(policy_file: Path, tmp_path: Path) -> None:
    """The check is not a wall: the env's own kwargs (and an int for a float) pass."""
    policy = load_policy(_tampered(policy_file, tmp_path, kwargs={"g": 10}))
    env = policy.make_env()
    assert env.unwrapped.g == 10
    env.close()
