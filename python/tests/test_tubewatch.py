"""tubewatch's Python package against the CLI on the same inputs (issue 16).

Run by ctest (`python_pytest`, PYTHONPATH=build/python) and by hand:
    PYTHONPATH=build/python TUBEWATCH_CLI=build/tubewatch python3 -m pytest -q python/tests
Tests that read ../shared skip without it, and fail instead when CI=true.
"""
import json
import math
import os
import pathlib
import subprocess
from fractions import Fraction

import numpy as np
import pytest

import tubewatch as tw

ROOT = pathlib.Path(__file__).resolve().parents[2]
SHARED = ROOT.parent / "shared"
CLI = os.environ.get("TUBEWATCH_CLI", str(ROOT / "build" / "tubewatch"))
PAPER_SCENE = str(ROOT / "examples" / "scenes" / "u2is-paper.yaml")
DRONE = str(ROOT / "examples" / "models" / "tello-u2is-drone.yaml")


def shared(rel):
    p = SHARED / rel
    if not p.exists():
        if os.environ.get("CI") == "true":
            pytest.fail(f"{p} is missing on a CI machine")
        pytest.skip(f"{p} not here (a clone without ../shared)")
    return str(p)


def cli_json(*args):
    if not os.path.exists(CLI):
        if os.environ.get("CI") == "true":
            pytest.fail(f"no CLI at {CLI}")
        pytest.skip(f"no CLI at {CLI} (set TUBEWATCH_CLI)")
    out = subprocess.run([CLI, *args, "--json"], check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def same(py_value, cli_value):
    # JSON writes an undefined score as null.
    if cli_value is None:
        return py_value is None or (isinstance(py_value, float) and not math.isfinite(py_value))
    return py_value == cli_value


def test_paper_experiment_equals_the_cli():
    log = shared("data/tello-u2is/command.txt")
    py = tw.monitor(log, scene=PAPER_SCENE, model="paper", sensor_box=0.1, horizons=(1, 3, 12, 15))
    cli = cli_json("monitor", "--log", log, "--scene", PAPER_SCENE, "--model", "paper", "--sensor-box", "0.1",
                   "--horizons", "1,3,12,15")
    assert len(py) == len(cli["horizons"]) == 4
    for h, c in zip(py, cli["horizons"]):
        assert h.horizon_s == c["horizon_s"]
        for k in ("c_cap", "c_sub", "comparisons", "mean_width_m", "max_width_m"):
            assert same(h.scores[k], c[k]), k
        assert h.collision == c["collision"]
        assert h.first_collision_obstacle == c["first_collision_obstacle"]
        assert h.tubes == c["tubes"]


def test_closed_loop_on_the_held_out_flight_equals_the_cli():
    log = shared("data/tello-u2is/data1.txt")
    py = tw.monitor(log, scene=PAPER_SCENE, model=DRONE, mode="closed-loop", horizons=(1,), skip=1.0)
    cli = cli_json("monitor", "--log", log, "--skip", "1", "--scene", PAPER_SCENE, "--model", DRONE,
                   "--mode", "closed-loop", "--horizons", "1")
    h, c = py[0], cli["horizons"][0]
    assert h.scores["comparisons"] == c["comparisons"] > 3000
    assert h.scores["c_sub"] == c["c_sub"] == 1.0          # held out, the model's sensor box (5 mm)
    assert h.scores["mean_width_m"] == c["mean_width_m"]
    assert h.collision is False and c["collision"] is False


def test_tube_arrays_are_the_tubes():
    log = shared("data/tello-u2is/command.txt")
    h = tw.monitor(log, scene=PAPER_SCENE, model="paper", sensor_box=0.1, horizons=(1,))[0]
    a = h.tube_arrays()
    n = a["lo"].shape[0]
    assert a["hi"].shape == (n, 3) and a["t0"].shape == (n,) and a["tube"].shape == (n,)
    assert np.all(a["lo"] <= a["hi"]) and np.all(a["t0"] <= a["t1"])
    assert a["start"].shape == (h.tubes,)
    assert np.all(np.diff(a["tube"]) >= 0) and a["tube"][-1] == h.tubes - 1
    # Each tube's first box holds the measurement it starts from (+- the sensor box).
    t = tw.read_log(log)
    for k in range(h.tubes):
        first = np.flatnonzero(a["tube"] == k)[0]
        p = t.position[a["start_sample"][k]]
        assert np.all(a["lo"][first] <= p + 1e-9) and np.all(p - 1e-9 <= a["hi"][first])


def test_identify_equals_the_cli():
    log = shared("data/tello-u2is/command.txt")
    py = tw.identify(log, horizon=1.0)
    cli = cli_json("identify", "--log", log, "--horizon", "1", "--out", str(pathlib.Path(os.environ.get(
        "TMPDIR", "/tmp")) / "tw-py-identify.yaml"))
    assert py["proved"]["c_sub"] == 1.0 and cli["proved"]["c_sub"] == 1.0
    assert py["proved"]["comparisons"] == cli["proved"]["comparisons"]
    assert list(py["latency_s"]) == cli["latency_s"]
    assert list(py["heading_rad"]) == cli["heading_rad"]
    for a, c in zip(py["axes"], cli["axes"]):
        assert list(a["k"]) == c["k"] and list(a["tau"]) == c["tau"] and list(a["d"]) == c["d"]
    # The model it returns is the monitor's: c_sub = 1 again on the training flight.
    h = tw.monitor(log, model=py["model"], horizons=(1,), stride=10)[0]
    assert h.scores["c_sub"] == 1.0


def test_online_replay_equals_the_cli():
    log = shared("data/tello-u2is/command.txt")
    py = tw.monitor_online(log, scene=PAPER_SCENE, model=DRONE, horizons=(1,))
    cli = cli_json("monitor", "--online", "--log", log, "--scene", PAPER_SCENE, "--model", DRONE, "--horizons", "1")
    for k in ("updates", "alarms", "alarm_updates", "model_failures", "outliers", "dropouts"):
        assert py[0][k] == cli["horizons"][0][k], k
    assert py[0]["alarms"] == 0 and py[0]["model_failures"] == 0


def test_plan_fly_monitor_round_trip_is_deterministic(tmp_path):
    p1 = tw.plan(iterations=800, seed=3)
    p2 = tw.plan(iterations=800, seed=3)
    assert p1["success"] and np.array_equal(p1["path"], p2["path"])
    f = tw.fly(p1["path"], seed=3)
    assert f["reached_goal"]
    log = f["log"]
    assert log.position.shape == (len(log), 3) and not np.isnan(log.truth).any()
    out = tmp_path / "flight.csv"
    tw.write_flight_log(str(out), log)
    again = tw.read_log(out)
    assert np.allclose(again.position, log.position, atol=1e-9)
    h = tw.monitor(log, model="sim-drone", horizons=(1,), stride=10)[0]
    cli = cli_json("monitor", "--log", str(out), "--model", "sim-drone", "--horizons", "1", "--stride", "10")
    assert h.scores["comparisons"] == cli["horizons"][0]["comparisons"]
    assert h.scores["c_sub"] == cli["horizons"][0]["c_sub"]


def test_errors_arrive_as_exceptions_with_the_messages(tmp_path):
    bad = tmp_path / "scene.yaml"
    bad.write_text("arena:\n  min: [0, 0, 0]\n  max: [1, 1, nope]\n")
    with pytest.raises(tw.Error) as e:
        tw.load_scene(str(bad))
    assert "scene.yaml" in str(e.value)
    with pytest.raises(tw.InputError, match="cannot open"):
        tw.read_log(tmp_path / "missing.csv")
    t = np.array([0.0, 0.01, 0.005])
    z = np.zeros((3, 3))
    with pytest.raises(tw.InputError, match="increase"):
        tw.flight_log(t, z, z, z)
    zn = z.copy()
    zn[1, 0] = np.nan
    with pytest.raises(tw.InputError, match="finite"):
        tw.flight_log(np.array([0.0, 0.01, 0.02]), zn, z, z)
    with pytest.raises(tw.SettingError, match="--mode"):
        tw.monitor(tw.flight_log(np.array([0.0, 0.01]), z[:2], z[:2], z[:2]), mode="sideways")
    with pytest.raises(ValueError):  # SettingError is a ValueError
        tw.model_of("no-such-model-file.yaml")


def test_intervals_are_outward_rounded_values():
    third = tw.Interval(1.0) / tw.Interval(3.0)
    assert Fraction(third.lb) * 3 <= 1 <= Fraction(third.ub) * 3 and third.lb < third.ub
    s = tw.Interval(0.1) + tw.Interval(0.2)
    assert Fraction(s.lb) <= Fraction(0.1) + Fraction(0.2) <= Fraction(s.ub)
    assert (tw.Interval(0, 2) & tw.Interval(1, 3)) == tw.Interval(1, 2)
    assert (tw.Interval(0, 1) | tw.Interval(2, 3)) == tw.Interval(0, 3)
    assert tw.Interval(2, 1).is_empty()


def test_the_online_monitor_fed_by_hand_agrees_with_the_replay():
    log = tw.read_log(shared("data/tello-u2is/command.txt"))
    scene = tw.load_scene(PAPER_SCENE)
    model = tw.load_model(DRONE)
    path = tw.route_of(log)
    inputs = tw.online_measurements(log, path)
    assert len(inputs) == len(log)
    dt = (log.t[-1] - log.t[0]) / (len(log) - 1)
    mon = tw.OnlineMonitor(scene, model, path, horizon_s=1.0, control_period_s=dt, sensor_box_m=0.005)
    out = [mon.update(*m) for m in inputs]
    assert all(status == "accepted" for status, *_ in out)
    replay = tw.monitor_online(log, scene=scene, model=model, horizons=(1,), warm_up=0.0)[0]
    # Alarms counted as the replay does (transitions into "collision possible"), warm-up included.
    alarms = sum(1 for a, b in zip(out, out[1:]) if b[1] == "collision-possible" and a[1] != "collision-possible")
    alarms += out[0][1] == "collision-possible"
    assert alarms == replay["alarms"]
    lo, hi = mon.verdict_box()
    assert all(l <= h for l, h in zip(lo, hi))
    # A bad sample is a status, not an exception.
    t, *_rest, tracker = inputs[-1]
    status, verdict, _, _ = mon.update(t + 0.01, float("nan"), 0, 0, 0, 0, 0, tracker)
    assert status == "not-finite"
    status, *_ = mon.update(t - 1.0, 0, 0, 0, 0, 0, 0, tracker)
    assert status == "time-backwards"
