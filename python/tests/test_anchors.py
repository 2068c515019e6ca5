"""scripts/anchors.py, the published walkers' scores beside strider's: on a
few test episodes, strider's committed hardcore walker scores the same,
episode for episode, in strider's env, in the real Gymnasium and in
`strider evaluate`, and the table reports those episodes; estool's network format is read as its
model.py reads it. The published walkers' own files come from git mirrors
that CI does not have, so their figures are the script's run outside CI
(docs/results/anchors/)."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from conftest import BUILD_DIR, SOURCE_DIR, STRIDER, build_pybox2d, require_gymnasium

SCRIPT = SOURCE_DIR / "scripts" / "anchors.py"
WALKER = SOURCE_DIR / "policies" / "es_hardcore_walker.pb"


def run(args, tmp_path):
    env = {**os.environ, "PYTHONPATH": str(BUILD_DIR / "python")}
    return subprocess.run([sys.executable, str(SCRIPT), "--build-dir", str(BUILD_DIR),
                           "--json", str(tmp_path / "episodes.json"), *args],
                          capture_output=True, text=True, env=env, timeout=300)


def test_strider_walker_scores_the_same_in_both_envs(tmp_path):
    require_gymnasium()
    build_pybox2d()
    out = run(["--strider", str(WALKER), "--episodes", "3"], tmp_path)
    assert out.returncode == 0, out.stderr
    assert "3 of 3 episodes the same in both envs" in out.stdout, out.stdout
    episodes = json.loads((tmp_path / "episodes.json").read_text())
    ours, theirs = (episodes[f"strider es_hardcore_walker.pb | {e}"]
                    for e in ("strider", "gymnasium"))
    assert ours == theirs
    assert [e["seed"] for e in ours] == [2**31, 2**31 + 1, 2**31 + 2]
    # The episodes `strider evaluate` plays (a fresh world for each seed).
    evaluated = subprocess.run([STRIDER, "evaluate", str(WALKER), "--episodes", "3", "--jsonl"],
                               capture_output=True, text=True, timeout=120)
    assert evaluated.returncode == 0, evaluated.stderr
    rows = [json.loads(line) for line in evaluated.stdout.splitlines()]
    assert [(r["seed"], r["ret"], r["steps"]) for r in rows] == \
        [(e["seed"], e["return"], e["steps"]) for e in ours]
    mean = np.mean([e["return"] for e in ours])
    row = [line for line in out.stdout.splitlines()
           if line.startswith("| strider es_hardcore_walker.pb | strider |")]
    assert row and f"| {mean:.2f} |" in row[0], out.stdout
    assert "no --estool mirror" in out.stdout and "no --dgriff mirror" in out.stdout


def test_estool_network_is_read_as_its_model_py_reads_it():
    sys.path.insert(0, str(SOURCE_DIR / "scripts"))
    import anchors
    rng = np.random.default_rng(3)
    params = rng.normal(size=24 * 40 + 40 + 40 * 40 + 40 + 40 * 4 + 4).tolist()
    policy = anchors.EstoolPolicy(params)
    obs = rng.normal(size=24)
    w1 = np.array(params[:960]).reshape(24, 40)
    b1 = np.array(params[960:1000])
    w2 = np.array(params[1000:2600]).reshape(40, 40)
    b2 = np.array(params[2600:2640])
    w3 = np.array(params[2640:2800]).reshape(40, 4)
    b3 = np.array(params[2800:])
    want = np.tanh(np.tanh(np.tanh(obs @ w1 + b1) @ w2 + b2) @ w3 + b3)
    np.testing.assert_array_equal(policy(obs), want)
    with pytest.raises(SystemExit, match="2805 parameters"):
        anchors.EstoolPolicy(params + [0.0])
