"""Validate a model on many logs, serially and on a 2-worker Dask LocalCluster (issue 16).

    python3 examples/python/batch_dask.py [--logs 200] [--model sim-drone] [--horizons 1,3] [--mode open-loop]
        [--dir DIR] [--seed 1]

Flies --logs domain-randomised flights (one planned path, flight k with seed
seed + k: gains, lags, latency, heading, wind and noise drawn per flight), writes
them as CSV, then monitors them all with the model, first in this process and then
spread over the cluster, and prints the pooled scores and both wall times.
"""
import argparse
import pathlib
import subprocess
import sys
import tempfile
import time

import tubewatch as tw
import tubewatch.batch as twb

def main():
    ROOT = pathlib.Path(__file__).resolve().parents[2]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--logs", type=int, default=200)
    ap.add_argument("--model", default="sim-drone")
    ap.add_argument("--horizons", default="1,3")
    ap.add_argument("--dir", default=None)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--mode", default="open-loop", help="open-loop or closed-loop")
    ap.add_argument("--cli", default=str(ROOT / "build" / "tubewatch"), help="tubewatch CLI, for fly --randomize")
    a = ap.parse_args()
    horizons = [float(h) for h in a.horizons.split(",")]
    out = pathlib.Path(a.dir or tempfile.mkdtemp(prefix="tubewatch-batch-"))
    out.mkdir(parents=True, exist_ok=True)

    path = out / "path.csv"
    subprocess.run([a.cli, "plan", "--seed", str(a.seed), "--out", str(path)], check=True, capture_output=True)
    logs = []
    for k in range(a.logs):
        log = out / f"flight{k:04d}.csv"
        if not log.exists():
            subprocess.run([a.cli, "fly", "--path", str(path), "--randomize", "--seed", str(a.seed + k), "--out", str(log)],
                           check=True, capture_output=True)
        logs.append(log)
        if sys.stderr.isatty():
            print(f"\rflights {k + 1}/{a.logs}", end="", file=sys.stderr)
    if sys.stderr.isatty():
        print(file=sys.stderr)

    t0 = time.perf_counter()
    serial = twb.validate_logs(logs, model=a.model, horizons=horizons, sensor_box=0.005, mode=a.mode)
    t_serial = time.perf_counter() - t0

    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        client.run(lambda: __import__("tubewatch"))  # workers import the package before the clock starts
        t0 = time.perf_counter()
        parallel = twb.validate_logs(logs, model=a.model, horizons=horizons, sensor_box=0.005, mode=a.mode,
                                        client=client)
        t_parallel = time.perf_counter() - t0

    assert parallel["pooled"] == serial["pooled"], "the cluster and the serial run differ"
    for h, p in serial["pooled"].items():
        print(f"{h:g} s: {p['logs']} logs, {p['comparisons']} comparisons, c_cap {p['c_cap']:.4f}, c_sub {p['c_sub']:.4f}, "
              f"collision flagged on {p['collisions']} logs")
    print(f"logs with a comparison outside: {len(serial['failed_logs'])}; unreadable: {len(serial['errors'])}")
    print(f"wall time: serial {t_serial:.2f} s, 2-worker LocalCluster {t_parallel:.2f} s "
          f"({t_serial / t_parallel:.2f}x); logs in {out}")


# Dask starts its worker processes with "spawn", which imports this file again:
# the work must not run at import.
if __name__ == "__main__":
    main()
