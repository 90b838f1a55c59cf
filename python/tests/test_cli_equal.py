"""The module's results against the CLI's files: the same columns and, to the last bit, the
same numbers (history.csv holds the shortest text that reads back to the same double, and
Python's float() reads it back exactly); the same summary.json content (but the timings)."""

import csv
import json
import os
import subprocess

import numpy as np
import pytest

import flextrack
from conftest import EXAMPLE1, MODELS

CLI = os.environ.get("FLEXTRACK_CLI")
# Measurements of the process, not results: timings and the build's peak memory.
TIMINGS = ("wall_seconds", "build_seconds", "build_peak_rss_mb")


def cli_run(scene_path, out_dir):
    if not CLI:
        pytest.skip("FLEXTRACK_CLI is not set (run through ctest)")
    r = subprocess.run([CLI, "run", str(scene_path), "--out", str(out_dir)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    with open(out_dir / "history.csv", newline="") as f:
        rows = list(csv.reader(f))
    with open(out_dir / "summary.json") as f:
        summary = json.load(f)
    return rows[0], np.array([[float(x) for x in row] for row in rows[1:]]), summary


def bits(a):
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


@pytest.mark.parametrize("name", ["example1.json", "two_span.json", "rail_vehicle_train.json"])
def test_history_and_summary_equal_the_cli(name, tmp_dir):
    header, table, summary = cli_run(MODELS / name, tmp_dir)
    res = flextrack.run_scene(str(MODELS / name))
    h = res["history"]
    assert list(h) == header
    for j, col in enumerate(header):
        assert h[col].dtype == np.float64 and h[col].shape == (table.shape[0],)
        # bit for bit: -0.0 and 0.0 differ here, NaN would not equal itself
        np.testing.assert_array_equal(bits(h[col]), bits(table[:, j]), err_msg=col)
    mine = {k: v for k, v in res["summary"].items() if k not in TIMINGS}
    theirs = {k: v for k, v in summary.items() if k not in TIMINGS}
    assert mine == theirs
    assert res["summary"]["complete"] is True


def test_scene_from_dict_runs_as_the_file(tmp_dir):
    with open(EXAMPLE1) as f:
        d = json.load(f)
    a = flextrack.run_scene(str(EXAMPLE1))
    b = flextrack.run_scene(d)
    for col in a["history"]:
        np.testing.assert_array_equal(bits(a["history"][col]), bits(b["history"][col]), err_msg=col)
    assert b["summary"]["scene"] == "<dict>"


def test_envelope_equals_the_cli(tmp_dir):
    # output.envelope: res["envelope"] holds the CLI's envelope.csv, bit for bit, and the
    # summary (deck_acceleration included) is the CLI's.
    with open(EXAMPLE1) as f:
        d = json.load(f)
    d.setdefault("output", {})["envelope"] = {"every": 4, "acceleration_cutoff": "en1990", "deck": "ballasted"}
    scene = tmp_dir / "envelope_scene.json"
    scene.write_text(json.dumps(d))
    out = tmp_dir / "out"
    _, _, summary = cli_run(scene, out)
    with open(out / "envelope.csv", newline="") as f:
        rows = list(csv.reader(f))
    res = flextrack.run_scene(str(scene))
    env = res["envelope"]
    assert list(env) == rows[0]
    table = np.array([[float(x) for x in row] for row in rows[1:]])
    for j, col in enumerate(rows[0]):
        np.testing.assert_array_equal(bits(env[col]), bits(table[:, j]), err_msg=col)
    mine = {k: v for k, v in res["summary"].items() if k not in TIMINGS}
    theirs = {k: v for k, v in summary.items() if k not in TIMINGS}
    assert mine == theirs
    assert mine["deck_acceleration"]["limit [m/s^2]"] == 3.5
