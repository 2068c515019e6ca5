"""Paths the tests share (set by CTest: python/tests/CMakeLists.txt)."""

import json
import os
import pathlib

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("STRIDER_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
BUILD_DIR = pathlib.Path(os.environ.get("STRIDER_BUILD_DIR", SOURCE_DIR / "build"))
SHARED_DIR = pathlib.Path(os.environ.get("STRIDER_SHARED_DIR", SOURCE_DIR.parent / "shared"))
STRIDER = os.environ.get("STRIDER_BINARY", str(BUILD_DIR / "app" / "strider"))
GOLDEN = SHARED_DIR / "reference" / "golden"
ES_POLICY = SOURCE_DIR / "policies" / "es_bipedal_walker.pb"
A3C_POLICY = SOURCE_DIR / "policies" / "a3c_bipedal_walker.pb"


def golden_lines(name):
    """The JSON objects of a golden file (the reference's recordings)."""
    path = GOLDEN / name
    if not path.exists():
        pytest.fail(f"{path} is missing: the tests need ../shared beside the checkout "
                    "(or STRIDER_SHARED_DIR)")
    with open(path) as f:
        return [json.loads(line) for line in f]
