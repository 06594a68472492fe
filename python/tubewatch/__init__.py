"""tubewatch: guaranteed monitoring of a drone's flight with interval analysis.

The C++ library's types and functions (tubewatch._core), and helpers below that take
the CLI's options with the CLI's defaults, so that `monitor(...)` here and
`tubewatch monitor ...` on the same inputs give the same numbers
(python/tests/test_tubewatch.py checks it). Errors are exceptions with the C++
messages: InputError and SettingError (ValueError), ValidationError (RuntimeError).

    import tubewatch as tw
    log = tw.read_log("../shared/data/tello-u2is/command.txt")
    for h in tw.monitor(log, scene="examples/scenes/u2is-paper.yaml", model="paper",
                        sensor_box=0.1, horizons=(1, 3, 12, 15)):
        print(h.horizon_s, h.scores["c_cap"], h.scores["c_sub"], h.collision)
"""
from __future__ import annotations

import os
from typing import Iterable, Optional, Sequence, Union

import numpy as np

from ._core import (  # noqa: F401  (re-exported)
    ClosedLoopSettings,
    DroneIdentifySettings,
    Error,
    FlightLog,
    HorizonResult,
    InputError,
    Interval,
    Model,
    MonitorMode,
    MonitorSettings,
    Obstacle,
    OnlineMonitor,
    PiSettings,
    PlannerSettings,
    Scene,
    SettingError,
    TrackerState,
    ValidationError,
    __version__,
    drop_first_seconds,
    flight_log,
    fly as _fly,
    identify_drone,
    load_model,
    load_scene,
    model_preset,
    online_measurements,
    monitor_flight,
    parse_model,
    parse_scene,
    plan as _plan,
    read_flight_log,
    replay_online,
    route_of,
    save_model,
    save_scene,
    u2is_paper_scene,
    u2is_scene,
    write_flight_log,
)

PathLike = Union[str, os.PathLike]


def read_log(path: PathLike, skip: float = 0.0) -> FlightLog:
    """A flight log (tubewatch CSV, the authors' format or PX4 ULog), its first `skip` s dropped."""
    log = read_flight_log(os.fspath(path))
    return drop_first_seconds(log, skip) if skip else log


def scene_of(scene: Union[None, PathLike, Scene]) -> Scene:
    """None: the built-in U2IS arena (the CLI's default); a path: a scene file."""
    if scene is None:
        return u2is_scene()
    if isinstance(scene, Scene):
        return scene
    return load_scene(os.fspath(scene))


def model_of(model: Union[PathLike, Model]) -> Model:
    """A preset name (paper, paper-eq8, sim-drone), a model file, or a Model."""
    if isinstance(model, Model):
        return model
    try:
        return model_preset(os.fspath(model))
    except SettingError:
        return load_model(os.fspath(model))


def log_of(log: Union[PathLike, FlightLog], skip: float = 0.0) -> FlightLog:
    if isinstance(log, FlightLog):
        return drop_first_seconds(log, skip) if skip else log
    return read_log(log, skip)


def _sensor_box(sensor_box: Optional[float], model: Model) -> float:
    # As the CLI: the given box, else the one the model was identified with, else 2 mm.
    if sensor_box is not None:
        return float(sensor_box)
    return model.sensor_box if model.sensor_box is not None else 0.002


def _closed_loop(kp, ki, saturation, control_rate, reach_margin, path, closed_loop_set) -> ClosedLoopSettings:
    c = ClosedLoopSettings()
    c.kp, c.ki, c.saturation = kp, ki, saturation
    c.control_rate_hz, c.reach_margin = control_rate, reach_margin
    if closed_loop_set not in ("box", "zonotope"):
        raise SettingError(f"--closed-loop-set: '{closed_loop_set}' is not box or zonotope")
    c.zonotope = closed_loop_set == "zonotope"
    if path is not None:
        c.path = np.asarray(path, dtype=float).reshape(-1, 3)
    return c


def monitor(log, scene=None, model="paper", mode: str = "open-loop", horizons: Iterable[float] = (1.0, 3.0, 12.0, 15.0),
            stride: int = 0, sensor_box: Optional[float] = None, inflation: Optional[float] = None,
            reach_margin: float = 0.2, kp: float = 1.8, ki: float = 0.0, saturation: float = 0.8,
            control_rate: float = 0.0, path=None, integrator: str = "exact", warm_up: Optional[float] = None,
            closed_loop_set: str = "box", skip: float = 0.0, keep_steps: bool = True) -> list:
    """`tubewatch monitor`: one HorizonResult per horizon (scores, verdicts, tube_arrays())."""
    m = model_of(model)
    st = MonitorSettings()
    if mode == "open-loop":
        st.mode = MonitorMode.OPEN_LOOP
    elif mode == "closed-loop":
        st.mode = MonitorMode.CLOSED_LOOP
    else:
        raise SettingError(f"--mode: expected open-loop or closed-loop, got '{mode}'")
    st.horizons_s = [float(h) for h in horizons]
    st.stride = int(stride)
    st.sensor_box_m = _sensor_box(sensor_box, m)
    st.warm_up_s = warm_up
    st.inflation_m = inflation
    st.reach_margin_m = reach_margin
    st.closed_loop = _closed_loop(kp, ki, saturation, control_rate, reach_margin, path, closed_loop_set)
    st.integrator = integrator
    st.keep_steps = keep_steps
    return monitor_flight(log_of(log, skip), scene_of(scene), m, st)


def monitor_online(log, scene=None, model="paper", horizons: Iterable[float] = (1.0,), sensor_box: Optional[float] = None,
                   kp: float = 1.8, ki: float = 0.0, saturation: float = 0.8, control_rate: float = 0.0,
                   reach_margin: float = 0.2, path=None, warm_up: Optional[float] = None, skip: float = 0.0) -> list:
    """`tubewatch monitor --online`: the online monitor fed the log sample by sample; per horizon
    a dict of counts (alarms, model_failures, outliers, dropouts), latencies and events."""
    m = model_of(model)
    cl = _closed_loop(kp, ki, saturation, control_rate, reach_margin, path, "box")
    return replay_online(log_of(log, skip), scene_of(scene), m, [float(h) for h in horizons],
                         _sensor_box(sensor_box, m), cl, warm_up)


def identify(logs: Union[PathLike, FlightLog, Sequence], horizon: float = 1.0, sensor_box: float = 0.005,
             stride: int = 10, blocks: int = 5, margin_factor: float = 2.0, airframe: str = "folds",
             skip: float = 0.0) -> dict:
    """`tubewatch identify` (the drone model): {'model', 'proved', 'cross_validated', 'axes', ...}."""
    if isinstance(logs, (str, os.PathLike, FlightLog)):
        logs = [logs]
    st = DroneIdentifySettings()
    st.horizon_s, st.sensor_box_m, st.stride = float(horizon), float(sensor_box), int(stride)
    st.blocks, st.margin_factor = int(blocks), float(margin_factor)
    if airframe not in ("folds", "fit"):
        raise SettingError(f"--airframe: expected folds or fit, got '{airframe}'")
    st.fold_span = airframe == "folds"
    return identify_drone([log_of(l, skip) for l in logs], st)


def plan(scene=None, planner: str = "rrtstar", iterations: int = 5000, seed: int = 1, goal_bias: float = 0.05,
         step: float = 0.5) -> dict:
    """`tubewatch plan`: {'success', 'path' (n, 3), 'cost', 'tree_nodes', 'tree_parents', ...}."""
    st = PlannerSettings()
    st.max_iterations, st.seed, st.goal_bias, st.step = int(iterations), int(seed), goal_bias, step
    return _plan(scene_of(scene), planner, st)


def fly(path, seed: int = 1, max_duration: float = 120.0, pi: Optional[PiSettings] = None) -> dict:
    """`tubewatch fly --path`: the simulated flight, {'log', 'reached_goal', 'duration_s'}."""
    return _fly(np.asarray(path, dtype=float).reshape(-1, 3), seed, pi if pi is not None else PiSettings(),
                max_duration)
