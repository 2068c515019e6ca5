"""Packages the extension CMake built (setuptools compiles nothing): the
wheel holds python/strider/*.py, build/python/strider/_strider*.so,
strider_gymnasium.py and strider_gymnasium.pth (which registers the ids when
a process imports gymnasium: Gymnasium 1.x loads no plugin entry points).
Setuptools' own build and egg-info folders go to a temporary folder, so that
an install leaves the checkout as it was."""

import atexit
import os
import pathlib
import shutil
import tempfile

from setuptools import Distribution, setup
from setuptools.command.build_py import build_py

HERE = pathlib.Path(__file__).resolve().parent
BUILD_DIR = pathlib.Path(os.environ.get("STRIDER_BUILD_DIR", HERE.parent / "build"))


class BuildPyWithExtension(build_py):
    def run(self):
        super().run()
        built = sorted((BUILD_DIR / "python" / "strider").glob("_strider*.so"))
        if not built:
            raise SystemExit(
                f"strider: no built module in {BUILD_DIR}/python/strider: build it first "
                "(cmake -S . -B build -G Ninja && ninja -C build strider_python, with "
                "python3-dev and pybind11-dev installed), or point STRIDER_BUILD_DIR at the "
                "build folder that has it")
        target = pathlib.Path(self.build_lib) / "strider"
        target.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built[-1], target / built[-1].name)
        # At the top of site-packages, where site.py runs a .pth file's line.
        shutil.copy2(HERE / "strider_gymnasium.pth", pathlib.Path(self.build_lib))


class BinaryDistribution(Distribution):
    def has_ext_modules(self):  # a platform wheel: it holds a compiled module
        return True


scratch = tempfile.mkdtemp(prefix="strider-setup-")
atexit.register(shutil.rmtree, scratch, ignore_errors=True)
setup(cmdclass={"build_py": BuildPyWithExtension}, distclass=BinaryDistribution,
      options={"build": {"build_base": scratch}, "egg_info": {"egg_base": scratch}})
