"""`pip install --no-build-isolation --no-index ./python` into a fresh venv
(with the system's numpy) works offline and imports the built module."""

import os
import pathlib
import shutil
import subprocess
import sys

from conftest import BUILD_DIR, SOURCE_DIR


def test_pip_installs_the_built_module_offline_into_a_venv(tmp_path):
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
    code = ("import strider, numpy as np; e = strider.make('BipedalWalker-v3'); "
            "o, _ = e.reset(seed=0); e.step(np.zeros(4)); print(strider.__file__)")
    out = subprocess.run([str(python), "-c", code], env=env, cwd=tmp_path,
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert pathlib.Path(out.stdout.strip()).is_relative_to(venv), out.stdout
