"""`pip install --no-build-isolation --no-index ./python` into a fresh venv
(with the system's numpy) works offline and imports the built module; with
the shared Gymnasium on the path, gymnasium.make("strider/...") works in a
process that never imported strider (the .pth hook for Gymnasium 1.x), and
the gymnasium.envs entry point is declared and registers the ids."""

import os
import pathlib
import subprocess
import sys

import pytest

from conftest import BUILD_DIR, GYMNASIUM_DIR, SOURCE_DIR, require_gymnasium

# Run in the venv with PYTHONPATH=<the shared Gymnasium> and nothing of strider's.
NEVER_IMPORTED = """
import importlib.metadata, sys
assert "strider" not in sys.modules and "gymnasium" not in sys.modules
import gymnasium
ids = ["strider/BipedalWalker-v3", "strider/BipedalWalkerHardcore-v3"]
assert all(i in gymnasium.registry for i in ids), "not registered at import gymnasium"
assert "strider" not in sys.modules, "registering imported strider"
env = gymnasium.make(ids[1])
obs, _ = env.reset(seed=0)
import strider
assert env.unwrapped.__class__ is strider.BipedalWalker
assert obs.tobytes() == strider.make(ids[1]).reset(seed=0)[0].tobytes()
assert gymnasium.make_vec(ids[0], 2).__class__ is strider.VectorEnv
# The entry point gym and Gymnasium 0.26-0.29 load (1.x loads none).
[ep] = [e for e in importlib.metadata.entry_points(group="gymnasium.envs") if e.name == "strider"]
assert ep.value == "strider_gymnasium:register_envs", ep.value
for i in ids:
    del gymnasium.registry[i]
assert ep.load()() is True and all(i in gymnasium.registry for i in ids)
print(strider.__file__)
"""


@pytest.fixture(scope="module")
def venv(tmp_path_factory):
    """A fresh venv with strider pip-installed offline; (python, environment)."""
    tmp_path = tmp_path_factory.mktemp("pip")
    venv = tmp_path / "venv"
    # --without-pip: the venv runs the system's pip (python3-pip), seen through
    # --system-site-packages, and installs into itself; ensurepip took 15 s.
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", "--without-pip",
                    str(venv)],
                   check=True)
    python = venv / "bin" / "python"
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env.update(STRIDER_BUILD_DIR=str(BUILD_DIR), PIP_NO_INDEX="1",
               PIP_DISABLE_PIP_VERSION_CHECK="1", PIP_NO_CACHE_DIR="1")
    before = sorted(p.name for p in (SOURCE_DIR / "python").iterdir())
    out = subprocess.run([str(python), "-m", "pip", "install", "--no-build-isolation",
                          "--no-index", str(SOURCE_DIR / "python")],
                         env=env, cwd=tmp_path, capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    assert sorted(p.name for p in (SOURCE_DIR / "python").iterdir()) == before  # no litter
    return python, env, venv


def test_pip_installs_the_built_module_offline_into_a_venv(venv, tmp_path):
    python, env, folder = venv
    code = ("import strider, numpy as np; e = strider.make('BipedalWalker-v3'); "
            "o, _ = e.reset(seed=0); e.step(np.zeros(4)); print(strider.__file__)")
    out = subprocess.run([str(python), "-c", code], env=env, cwd=tmp_path,
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert pathlib.Path(out.stdout.strip()).is_relative_to(folder), out.stdout


def test_gymnasium_makes_strider_envs_in_a_process_that_never_imported_strider(venv, tmp_path):
    require_gymnasium()
    python, env, folder = venv
    env = dict(env, PYTHONPATH=str(GYMNASIUM_DIR))
    out = subprocess.run([str(python), "-c", NEVER_IMPORTED], env=env, cwd=tmp_path,
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert pathlib.Path(out.stdout.strip()).is_relative_to(folder), out.stdout
