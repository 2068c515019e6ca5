"""The reference beside strider, for the scripts that run it: Gymnasium (a
given copy, ../shared/third_party's by default) on pybox2d 2.3.10, which
scripts/pybox2d.sh builds into <build>/pybox2d once. Used by
scripts/anchors.py and python/bench/against_gymnasium.py; the tests have
their own, which skips instead of exiting (python/tests/conftest.py)."""

import os
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]


def import_gymnasium(build_dir, gymnasium_dir, who):
    """The gymnasium module of gymnasium_dir on pybox2d 2.3.10 (built into
    build_dir/pybox2d if need be); exits naming `who` when the build fails."""
    out = subprocess.run(["bash", str(ROOT / "scripts" / "pybox2d.sh"),
                          str(pathlib.Path(build_dir) / "pybox2d")],
                         env={**os.environ, "PYTHON": sys.executable},
                         capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"{who}: pybox2d: {out.stderr.strip()}")
    sys.path[:0] = [out.stdout.strip().splitlines()[-1], str(gymnasium_dir)]
    os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    import gymnasium
    return gymnasium
