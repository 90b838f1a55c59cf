"""The railway keys from Python: an HSLM train and a speed in km/h through run_scene give the
same history, bit for bit, as the hand-written wheel set at the same speed in m/s (the scene
reader is the CLI's), and the section-force probes and the deck envelope come back as arrays."""

import json

import numpy as np

import flextrack
from conftest import MODELS


def bridge(**changes):
    with open(MODELS / "studies" / "hslm_bridge_15m.json") as f:
        d = json.load(f)
    d["output"]["dt"] = 0.002
    d.update(changes)
    return d


def test_a_train_in_km_per_h_is_the_wheel_set_in_m_per_s():
    # 360 km/h is exactly 100 m/s (one rounding of 360000 / 3600).
    a = flextrack.run_scene(bridge(motion={"type": "constant_speed", "speed": {"km/h": 360}}))
    b = flextrack.run_scene(bridge(motion={"type": "constant_speed", "speed": 100.0}))
    for col in ("midspan [m]", "midspan acc [m/s^2]", "midspan moment [N m]", "reaction left [N]"):
        np.testing.assert_array_equal(a["history"][col], b["history"][col])
    # HSLM-A1 has 50 axles (EN 1991-2 Table 6.3: 8 + 4 + 2 (N + 1), N = 18) of 170 kN; the mass
    # is the sum of the loads / |g| (a division and a sum of 50: a few ulps, 1e-12 allowed).
    assert abs(a["summary"]["scene_info"]["m [kg]"] * 9.81 / (50 * 170e3) - 1) < 1e-12
    env = a["envelope"]
    assert "bending_moment [N m] max" in env and len(env["s [m]"]) == 31  # 30 elements, every node
    # At midspan the envelope's moment is the probe's largest value (the same section, bit for bit).
    k = int(np.argmin(np.abs(env["s [m]"] - 7.5)))
    assert env["bending_moment [N m] max"][k] == a["history"]["midspan moment [N m]"].max()


def test_a_rail_vehicle_reports_comfort_and_wheel_unloading_from_its_own_history():
    # The summary's comfort figure is the largest |car-body vertical acceleration| over the
    # comfort probes' columns of the same rows (the same doubles: equal, not close), its level
    # the EN 1990 A2.4.4.3 band it falls in (1.0 / 1.3 / 2.0 m/s^2), and the maximum dQ/Q0 the
    # largest of the per-wheel ones.
    res = flextrack.run_scene(str(MODELS / "rail_vehicle_train.json"))
    h, info = res["history"], res["summary"]["scene_info"]
    comfort = [c for c in h if c.startswith("comfort_")]
    assert len(comfort) == 8  # front and rear of each of the 4 car bodies
    b_v = max(np.abs(h[c]).max() for c in comfort)
    assert info["comfort: max car-body vertical acceleration [m/s^2]"] == b_v
    bands = [(1.0, "very good"), (1.3, "good"), (2.0, "acceptable"), (np.inf, "beyond acceptable")]
    assert info["comfort: EN 1990 A2.4.4.3 level"] == next(name for lim, name in bands if b_v <= lim)
    per_wheel = [v for k, v in info.items() if k.startswith("wheel unloading: w") and k.endswith(" dQ/Q0")]
    assert len(per_wheel) == 16
    assert info["wheel unloading: max dQ/Q0"] == max(per_wheel)
