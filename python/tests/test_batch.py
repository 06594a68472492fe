"""tubewatch.batch: the same pooled scores serially and on a 2-worker Dask LocalCluster."""
import os

import pytest

import tubewatch as tw
import tubewatch.batch as twb


def logs(tmp_path, n):
    paths = []
    p = tw.plan(iterations=600, seed=5)["path"]
    for s in range(n):
        f = tw.fly(p, seed=100 + s)
        path = tmp_path / f"sim{s}.csv"
        tw.write_flight_log(str(path), f["log"])
        paths.append(path)
    return paths


def test_serial_batch_pools_the_monitors_scores(tmp_path):
    paths = logs(tmp_path, 3)
    bad = tmp_path / "bad.csv"
    bad.write_text("t,x,y,z\n0,1,2\n")
    r = twb.validate_logs(paths + [bad], model="sim-drone", horizons=(1,), sensor_box=0.005)
    assert len(r["per_log"]) == 4 and len(r["errors"]) == 1 and "bad.csv" in r["errors"][0][1]
    one = [tw.monitor(p, model="sim-drone", horizons=(1,), sensor_box=0.005)[0] for p in paths]
    pooled = r["pooled"][1.0]
    assert pooled["logs"] == 3
    assert pooled["comparisons"] == sum(h.scores["comparisons"] for h in one)
    assert pooled["inclusions"] == sum(h.scores["inclusions"] for h in one)


def test_dask_local_cluster_gives_the_serial_result(tmp_path):
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        if os.environ.get("CI") == "true":
            pytest.fail("no dask.distributed on a CI machine (python3-distributed)")
        pytest.skip("no dask.distributed here (apt install python3-distributed)")
    paths = logs(tmp_path, 6)
    serial = twb.validate_logs(paths, model="sim-drone", horizons=(1, 3), sensor_box=0.005)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            parallel = twb.validate_logs(paths, model="sim-drone", horizons=(1, 3), sensor_box=0.005, client=client)
    assert parallel["pooled"] == serial["pooled"]
    assert parallel["failed_logs"] == serial["failed_logs"]
