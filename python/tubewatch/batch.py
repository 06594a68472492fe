"""Many logs at once (issue 16): does a model hold across all of them?

validate_logs() monitors each log (a file path: the tasks carry paths and plain
dicts, so they travel to Dask workers) and pools the scores. With a Dask client
(dask.distributed, Debian's python3-distributed) the logs are spread over its
workers; without one they run in this process. The results are the same either way
(python/tests/test_batch.py checks it); only the wall time differs.

    from dask.distributed import Client, LocalCluster
    import tubewatch.batch as twb
    with Client(LocalCluster(n_workers=2, threads_per_worker=1)) as client:
        r = twb.validate_logs(paths, model="model.yaml", horizons=(1,), client=client)
    print(r["pooled"][1.0]["c_sub"], r["failed_logs"])
"""
from __future__ import annotations

import os
from typing import Iterable, Optional, Sequence


def _one(path: str, model: str, horizons: Sequence[float], options: dict) -> dict:
    """Monitors one log; plain values only (picklable). An unreadable log is a result, not a crash."""
    import tubewatch as tw

    try:
        results = tw.monitor(path, model=model, horizons=horizons, keep_steps=False, **options)
    except tw.Error as e:
        return {"log": path, "error": str(e)}
    return {
        "log": path,
        "horizons": {h.horizon_s: {**h.scores, "tubes": h.tubes, "collision": h.collision} for h in results},
    }


def _many(paths: Sequence[str], model: str, horizons: Sequence[float], options: dict) -> list:
    return [_one(p, model, horizons, options) for p in paths]


def _pool(per_log: list, horizons: Iterable[float]) -> dict:
    pooled = {}
    for h in horizons:
        h = float(h)
        c = {"comparisons": 0, "intersections": 0, "inclusions": 0, "tubes": 0, "logs": 0, "collisions": 0}
        for r in per_log:
            s = r.get("horizons", {}).get(h)
            if s is None:
                continue
            c["logs"] += 1
            c["collisions"] += bool(s["collision"])
            for k in ("comparisons", "intersections", "inclusions", "tubes"):
                c[k] += s[k]
        n = c["comparisons"]
        c["c_cap"] = c["intersections"] / n if n else float("nan")
        c["c_sub"] = c["inclusions"] / n if n else float("nan")
        pooled[h] = c
    return pooled


def validate_logs(paths: Sequence[os.PathLike], model: str, horizons: Sequence[float] = (1.0,), client=None,
                  chunk: Optional[int] = None, **options) -> dict:
    """Monitors every log with `model` (a preset name or a model file path) and the CLI's
    monitor options (scene=, mode=, sensor_box=, stride=, ...: paths and plain values).
    With a client, `chunk` logs go in one task (default: four tasks per worker thread).

    Returns {'per_log': [...], 'pooled': {horizon: {c_cap, c_sub, comparisons, ...}},
    'failed_logs': [logs where some comparison fell outside], 'errors': [unreadable logs]}.
    """
    paths = [os.fspath(p) for p in paths]
    horizons = [float(h) for h in horizons]
    model = os.fspath(model)
    if client is None:
        per_log = [_one(p, model, horizons, options) for p in paths]
    else:
        # Logs go to the workers in chunks (a log of a 20 s flight takes ~10 ms, less
        # than a task's round trip): by default four chunks per worker thread.
        if chunk is None:
            threads = sum(client.nthreads().values()) or 1
            chunk = max(1, -(-len(paths) // (4 * threads)))
        parts = [paths[i:i + chunk] for i in range(0, len(paths), chunk)]
        futures = client.map(_many, parts, model=model, horizons=horizons, options=options, pure=False)
        per_log = [r for part in client.gather(futures) for r in part]
    failed = [r["log"] for r in per_log
              if "horizons" in r and any(s["inclusions"] < s["comparisons"] for s in r["horizons"].values())]
    errors = [(r["log"], r["error"]) for r in per_log if "error" in r]
    return {"per_log": per_log, "pooled": _pool(per_log, horizons), "failed_logs": failed, "errors": errors}
