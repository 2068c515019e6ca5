"""Paths and helpers the tests share (set by CTest: python/tests/CMakeLists.txt).

When ../shared/third_party/gymnasium-3f0476a8 is there, it goes on sys.path
before any test imports strider, so that strider is built on the real
Gymnasium (gymnasium.Env, its Box, the registry), as a user's would be.
test_env.py checks the module without it, in a process of its own.
"""

import json
import os
import pathlib
import subprocess
import sys

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("STRIDER_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
BUILD_DIR = pathlib.Path(os.environ.get("STRIDER_BUILD_DIR", SOURCE_DIR / "build"))
SHARED_DIR = pathlib.Path(os.environ.get("STRIDER_SHARED_DIR", SOURCE_DIR.parent / "shared"))
STRIDER = os.environ.get("STRIDER_BINARY", str(BUILD_DIR / "app" / "strider"))
GOLDEN = SHARED_DIR / "reference" / "golden"
ES_POLICY = SOURCE_DIR / "policies" / "es_bipedal_walker.pb"
A3C_POLICY = SOURCE_DIR / "policies" / "a3c_bipedal_walker.pb"
GYMNASIUM_DIR = SHARED_DIR / "third_party" / "gymnasium-3f0476a8"
PYBOX2D_SOURCE = SHARED_DIR / "third_party" / "pybox2d-2.3.10"
PYBOX2D_SCRIPT = SOURCE_DIR / "scripts" / "pybox2d.sh"
MISSING_SHARED = "is missing: the test needs ../shared beside the checkout (or STRIDER_SHARED_DIR)"

if GYMNASIUM_DIR.is_dir() and str(GYMNASIUM_DIR) not in sys.path:
    sys.path.insert(0, str(GYMNASIUM_DIR))


def golden_lines(name):
    """The JSON objects of a golden file (the reference's recordings)."""
    path = GOLDEN / name
    if not path.exists():
        pytest.fail(f"{path} is missing: the tests need ../shared beside the checkout "
                    "(or STRIDER_SHARED_DIR)")
    with open(path) as f:
        return [json.loads(line) for line in f]


def require_gymnasium():
    """The shared Gymnasium 1.4.0 (on sys.path above); skips, with the reason,
    where its folder is missing."""
    if not GYMNASIUM_DIR.is_dir():
        pytest.skip(f"{GYMNASIUM_DIR} {MISSING_SHARED}", allow_module_level=True)
    import gymnasium
    assert gymnasium.__file__.startswith(str(GYMNASIUM_DIR) + os.sep), gymnasium.__file__
    assert gymnasium.__version__ == "1.4.0", gymnasium.__version__
    return gymnasium


def build_pybox2d():
    """The folder holding pybox2d 2.3.10's package Box2D, built once into
    $STRIDER_BUILD_DIR/pybox2d by scripts/pybox2d.sh; skips when a
    prerequisite is missing (the script exits 2 and says which)."""
    if not PYBOX2D_SOURCE.is_dir():
        pytest.skip(f"{PYBOX2D_SOURCE} {MISSING_SHARED}")
    proc = subprocess.run(
        ["bash", str(PYBOX2D_SCRIPT), str(BUILD_DIR / "pybox2d"), str(PYBOX2D_SOURCE)],
        env={**os.environ, "PYTHON": sys.executable},
        capture_output=True, text=True, timeout=900)
    if proc.returncode == 2:
        pytest.skip(proc.stderr.strip().splitlines()[-1])
    if proc.returncode != 0:
        pytest.fail(f"scripts/pybox2d.sh failed ({proc.returncode}):\n{proc.stderr}")
    return proc.stdout.strip().splitlines()[-1]


def import_reference():
    """(gymnasium, gymnasium.envs.box2d.bipedal_walker) on pybox2d 2.3.10:
    the reference, Gymnasium's own BipedalWalker."""
    gymnasium = require_gymnasium()
    pybox2d_lib = build_pybox2d()
    if pybox2d_lib not in sys.path:
        sys.path.insert(0, pybox2d_lib)
    os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    import Box2D
    assert Box2D.__file__.startswith(pybox2d_lib + os.sep), Box2D.__file__
    assert Box2D.__version__ == "2.3.10", Box2D.__version__
    try:
        import pygame  # noqa: F401  gymnasium.envs.box2d imports it (car_racing.py)
    except ImportError:
        pytest.skip("pygame is missing: gymnasium.envs.box2d imports it at import time "
                    "(its car_racing.py), even without rendering (apt-get install python3-pygame)")
    from gymnasium.envs.box2d import bipedal_walker
    return gymnasium, bipedal_walker


@pytest.fixture(scope="session")
def reference():
    """(gymnasium, gymnasium.envs.box2d.bipedal_walker), the real reference."""
    return import_reference()
