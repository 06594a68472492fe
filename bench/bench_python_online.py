#!/usr/bin/env python3
"""Issue 16's two speed targets for the Python package, as a timed program.

The online monitor fed from Python: the authors' whole real flight
(../shared/data/tello-u2is/command.txt), one OnlineMonitor.update() call per
sample, with the drone model identified on it
(examples/models/tello-u2is-drone.yaml), sensor box 5 mm and the u2is-paper scene.
The baseline is the same replay in C++ (tubewatch.replay_online, one C++ loop over
the same samples). It prints, per horizon:
  - the Python update rate (target: >= 10 kHz);
  - the C++ rate;
  - the difference of the two means: the binding's cost per update plus the
    Python loop's, minus the C++ replay's own bookkeeping (it times every update
    and keeps the events), so an upper bound of the binding's cost only when
    positive (target: < 5 us; the binding's round trip alone is ~0.8 us).
Best of --repeats runs.

    PYTHONPATH=build/python python3 bench/bench_python_online.py [--horizons 1,3] [--repeats 5]
"""
import argparse
import os
import sys
import time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
sys.path.insert(0, os.path.join(root, "build", "python"))

import tubewatch as tw  # noqa: E402
from tubewatch import _core  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--horizons", default="1,3")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--shared", default=os.path.join(root, "..", "shared"))
    a = ap.parse_args()
    log_path = os.path.join(a.shared, "data", "tello-u2is", "command.txt")
    if not os.path.exists(log_path):
        print(f"bench_python_online: {log_path} not found (--shared)", file=sys.stderr)
        return 2
    log = tw.read_log(log_path)
    model = tw.model_of(os.path.join(root, "examples", "models", "tello-u2is-drone.yaml"))
    scene = tw.scene_of(os.path.join(root, "examples", "scenes", "u2is-paper.yaml"))
    route = _core.route_of(log)
    pi = _core.PiSettings()
    inputs = _core.online_measurements(log, route, pi)
    period = (inputs[-1][0] - inputs[0][0]) / (len(inputs) - 1)
    n = len(inputs)
    print(f"{n} updates of command.txt, drone model, sensor box 5 mm, best of {a.repeats}")
    print(f"{'horizon':>8} {'python us':>10} {'python kHz':>11} {'C++ us':>8} {'C++ kHz':>8} {'py - C++ us':>12}")
    for h in (float(x) for x in a.horizons.split(",")):
        best_py = best_cpp = float("inf")
        for _ in range(a.repeats):
            mon = _core.OnlineMonitor(scene, model, route, pi, h, period, 0.005, None)
            t0 = time.perf_counter()
            for m in inputs:
                mon.update(*m)
            best_py = min(best_py, (time.perf_counter() - t0) / n)
            t0 = time.perf_counter()
            tw.monitor_online(log, scene=scene, model=model, horizons=[h], sensor_box=0.005, warm_up=0.0)
            best_cpp = min(best_cpp, (time.perf_counter() - t0) / n)
        print(f"{h:>7g}s {best_py * 1e6:>10.1f} {1e-3 / best_py:>11.2f} {best_cpp * 1e6:>8.1f} "
              f"{1e-3 / best_cpp:>8.2f} {(best_py - best_cpp) * 1e6:>12.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
