"""ihi.sweep: serial, on a real dask.distributed LocalCluster (scheduler and worker processes on
localhost), with a failing case, a killed worker and a resumed folder."""
import json
import os
import signal
import sys
import threading
import time

import pandas as pd
import pytest

import ihi
from conftest import DATA

STRAIGHT = os.path.join(DATA, "straight_short.toml")
GRID = {"ice.thickness": [0.03, 0.04, 0.05], "manoeuvre.speed": [0.2, 0.3, 0.4]}
TIMEOUT = 120  # s per Dask sweep: a hung cluster fails the test instead of the whole suite


def on_cluster(*args, **kwargs):
    """ihi.sweep(*args, **kwargs) with a time limit."""
    out = {}

    def target():
        try:
            out["table"] = ihi.sweep(*args, **kwargs)
        except BaseException as e:  # re-raised in the test's thread
            out["error"] = e

    t = threading.Thread(target=target, daemon=True)
    t.start()
    t.join(TIMEOUT)
    assert not t.is_alive(), f"the sweep on the cluster took more than {TIMEOUT} s"
    if "error" in out:
        raise out["error"]
    return out["table"]


@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                       silence_logs=40)
    c = distributed.Client(cluster, timeout=60)
    yield c
    c.close()
    cluster.close()


@pytest.fixture(scope="module")
def serial_grid():
    return ihi.sweep(STRAIGHT, GRID)


def test_grid_cases_are_named_and_ordered():
    cases = ihi.sweep_cases(STRAIGHT, GRID)
    assert [c.name for c in cases] == [f"case_{i:05d}" for i in range(9)]
    assert cases[1].params == {"ice.thickness": 0.03, "manoeuvre.speed": 0.3}  # the last key varies fastest
    assert cases[3].params == {"ice.thickness": 0.04, "manoeuvre.speed": 0.2}


def test_serial_grid_table(serial_grid):
    t = serial_grid
    assert isinstance(t, pd.DataFrame) and len(t) == 9 and t["error"].isna().all()
    assert list(t.columns[:5]) == ["case", "name", "ice.thickness", "manoeuvre.speed", "error"]
    # each row is the run of its scenario with the overrides
    r = ihi.run(STRAIGHT, {"ice.thickness": 0.05, "manoeuvre.speed": 0.2})
    assert t.loc[6, "X_total_mean_N"] == r.summary["X_total_mean_N"]
    # thicker ice, more resistance at every speed
    for v in (0.2, 0.3, 0.4):
        x = t[t["manoeuvre.speed"] == v].sort_values("ice.thickness")["X_total_mean_N"].to_numpy()
        assert x[0] > x[1] > x[2]
    # on one thread: the same numbers (the base speed is 0.3 m/s: cases 1 and 7 of the grid)
    one = ihi.sweep(STRAIGHT, {"ice.thickness": [0.03, 0.05]}, threads=1)
    assert one["X_total_mean_N"].tolist() == [t.loc[1, "X_total_mean_N"], t.loc[7, "X_total_mean_N"]]


def test_grid_on_a_local_cluster_equals_the_serial_sweep(client, serial_grid):
    t = on_cluster(STRAIGHT, GRID, client=client)
    pd.testing.assert_frame_equal(t, serial_grid, check_exact=True)


def test_invalid_value_shows_its_error_in_its_row(client):
    grid = {"ice.thickness": [0.04, -0.01, 0.05]}
    serial = ihi.sweep(STRAIGHT, grid)
    t = on_cluster(STRAIGHT, grid, client=client)
    pd.testing.assert_frame_equal(t, serial, check_exact=True)
    assert t["error"].isna().tolist() == [True, False, True]
    assert "(override ice.thickness = -0.01): ice.thickness:" in t.loc[1, "error"] and "allowed" in t.loc[1, "error"]
    assert pd.isna(t.loc[1, "X_total_mean_N"]) and t.loc[2, "X_total_mean_N"] < t.loc[0, "X_total_mean_N"] < 0


def test_killed_worker_cases_are_recomputed(client):
    """A worker process is killed while it runs a case; the scheduler reruns its cases elsewhere
    (its nanny restarts it) and the table equals the serial one."""
    grid = {"manoeuvre.duration": [150.0, 160.0, 170.0, 180.0], "output.steady_from": [10.0]}
    serial = ihi.sweep(STRAIGHT, grid)
    killed = {}

    def kill_a_busy_worker():
        deadline = time.time() + 60
        while time.time() < deadline and not killed:
            busy = [w for w, keys in client.processing().items() if any(str(k).startswith("ihi-sweep-") for k in keys)]
            if busy:
                pids = client.run(os.getpid, workers=[busy[0]])
                time.sleep(0.3)  # let the case get under way
                os.kill(pids[busy[0]], signal.SIGKILL)
                killed[busy[0]] = pids[busy[0]]
            time.sleep(0.05)

    k = threading.Thread(target=kill_a_busy_worker)
    k.start()
    t = on_cluster(STRAIGHT, grid, client=client)
    k.join()
    assert killed, "no worker was busy with a case"
    pd.testing.assert_frame_equal(t, serial, check_exact=True)
    client.wait_for_workers(2, timeout=60)


def test_resume_skips_done_cases(out_dir):
    grid = {"ice.thickness": [0.03, 0.04, 0.05]}
    full = ihi.sweep(STRAIGHT, grid, results_dir=out_dir)
    cases = os.path.join(out_dir, "cases")
    assert sorted(os.listdir(cases)) == ["case_00000.json", "case_00001.json", "case_00002.json"]
    # forge case 1's result: a resumed sweep must take it from the folder, not run it again
    path = os.path.join(cases, "case_00001.json")
    with open(path) as f:
        rec = json.load(f)
    rec["summary"]["X_total_mean_N"] = 12345.0
    with open(path, "w") as f:
        json.dump(rec, f)
    os.remove(os.path.join(cases, "case_00002.json"))
    again = ihi.sweep(STRAIGHT, grid, results_dir=out_dir)
    assert again.loc[1, "X_total_mean_N"] == 12345.0
    assert again.loc[2, "X_total_mean_N"] == full.loc[2, "X_total_mean_N"]  # rerun: the same number
    assert again.loc[0, "X_total_mean_N"] == full.loc[0, "X_total_mean_N"]
    with pytest.raises(ValueError, match="another sweep"):
        ihi.sweep(STRAIGHT, {"ice.thickness": [0.06, 0.04]}, results_dir=out_dir)


def test_monte_carlo_samples_are_deterministic(client):
    dist = {"ice.thickness": ("uniform", 0.03, 0.05), "ice.flexural_strength": ("normal", 31.5e3, 2e3)}
    a = ihi.sweep_cases(STRAIGHT, samples=50, distributions=dist, seed=7)
    b = ihi.sweep_cases(STRAIGHT, samples=50, distributions=dist, seed=7)
    c = ihi.sweep_cases(STRAIGHT, samples=50, distributions=dist, seed=8)
    assert [x.values for x in a] == [x.values for x in b] and [x.values for x in a] != [x.values for x in c]
    h = [x.params["ice.thickness"] for x in a]
    s = [x.params["ice.flexural_strength"] for x in a]
    assert all(0.03 <= v < 0.05 for v in h)
    assert abs(sum(s) / len(s) - 31.5e3) < 4 * 2e3 / len(s) ** 0.5  # the mean within 4 standard errors
    # the first samples of a longer sweep are the same cases (a case depends only on seed and index)
    assert [x.values for x in ihi.sweep_cases(STRAIGHT, samples=60, distributions=dist, seed=7)[:50]] == [x.values for x in a]
    small = dict(samples=4, distributions={"ice.thickness": ("uniform", 0.03, 0.05)}, seed=3)
    pd.testing.assert_frame_equal(on_cluster(STRAIGHT, client=client, **small), ihi.sweep(STRAIGHT, **small), check_exact=True)
    with pytest.raises(ihi.InputError, match="uniform"):
        ihi.sweep_cases(STRAIGHT, samples=3, distributions={"ice.thickness": ("uniform", 0.05, 0.03)})
    with pytest.raises(ihi.InputError, match="either a grid or samples"):
        ihi.sweep_cases(STRAIGHT)


def test_resume_reruns_failed_cases(out_dir):
    grid = {"ice.thickness": [0.03, -1.0]}
    first = ihi.sweep(STRAIGHT, grid, results_dir=out_dir)
    assert first.loc[0, "error"] is None and "ice.thickness" in first.loc[1, "error"]
    # forge the failure's record: were it kept, the forged message would come back
    path = os.path.join(out_dir, "cases", "case_00001.json")
    with open(path) as f:
        rec = json.load(f)
    rec["error"] = "forged"
    with open(path, "w") as f:
        json.dump(rec, f)
    again = ihi.sweep(STRAIGHT, grid, results_dir=out_dir)
    assert again.loc[1, "error"] != "forged" and "ice.thickness" in again.loc[1, "error"]


def test_progress_plain_lines_without_tqdm(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "tqdm", None)  # import tqdm raises ImportError
    ihi.sweep(STRAIGHT, {"ice.thickness": [0.03, 0.04]}, threads=1, progress=True)
    err = capsys.readouterr().err.splitlines()
    lines = [ln for ln in err if ln.startswith("ihi.sweep: [")]
    assert len(lines) == 2 and lines[0].startswith("ihi.sweep: [1/2] case_0000") and "0 failed" in lines[0], err
    ihi.sweep(STRAIGHT, {"ice.thickness": [0.03]}, threads=1)
    assert "ihi.sweep" not in capsys.readouterr().err  # off by default


def test_progress_bar_with_tqdm(capsys):
    pytest.importorskip("tqdm")
    ihi.sweep(STRAIGHT, {"ice.thickness": [0.03, 0.04]}, threads=1, progress=True)
    err = capsys.readouterr().err
    assert "ihi.sweep" in err and "2/2" in err, err


def test_sweep_keys_are_checked_before_any_case_runs():
    with pytest.raises(ihi.InputError, match=r"grid\.ice\.thicknes: not a key of the scenario: unknown key \(allowed: "):
        ihi.sweep(STRAIGHT, {"ice.thicknes": [0.03, 0.04]})
    with pytest.raises(ihi.InputError, match=r"samples\.ice\.thicknes"):
        ihi.sweep_cases(STRAIGHT, samples=3, distributions={"ice.thicknes": ("uniform", 0.03, 0.05)})
