"""`ihi sweep`: two shards + `ihi sweep merge` = the unsharded table byte for byte; resume; errors."""
import os
import subprocess

import pandas as pd

import ihi
from conftest import DATA, tool

SWEEP = os.path.join(DATA, "grid_3x3.toml")


def ihi_cli(*args):
    return subprocess.run([tool("IHI_CLI")] + list(args), capture_output=True, text=True, timeout=600)


def read(path):
    with open(path, "rb") as f:
        return f.read()


def test_two_shards_and_merge_equal_the_unsharded_table(out_dir):
    full, s1, s2 = (os.path.join(out_dir, d) for d in ("full", "s1", "s2"))
    r = ihi_cli("sweep", SWEEP, "-o", full)
    assert r.returncode == 0, r.stderr
    assert "9 of 9 cases (9 run now, 0 done earlier, 0 failed)" in r.stdout
    for i, d in ((1, s1), (2, s2)):
        r = ihi_cli("sweep", SWEEP, "-o", d, "--shard", f"{i}/2", "-j", "1")
        assert r.returncode == 0, r.stderr
    assert len(os.listdir(os.path.join(s1, "cases"))) == 5 and len(os.listdir(os.path.join(s2, "cases"))) == 4
    merged = os.path.join(out_dir, "merged.csv")
    r = ihi_cli("sweep", "merge", s2, s1, "-o", merged)
    assert r.returncode == 0, r.stderr
    assert read(merged) == read(os.path.join(full, "results.csv"))
    # to standard output as well
    assert ihi_cli("sweep", "merge", s1, s2).stdout.encode() == read(merged)
    # the table: 9 rows in case order, the values of the grid, the same numbers as ihi.sweep
    t = pd.read_csv(merged, float_precision="round_trip")  # pandas' default parser may miss by an ulp
    assert t["case"].tolist() == list(range(9)) and (t["status"] == "ok").all()
    py = ihi.sweep(os.path.join(DATA, "straight_short.toml"),
                   {"ice.thickness": [0.03, 0.04, 0.05], "manoeuvre.speed": [0.2, 0.3, 0.4]})
    assert t["X_total_mean_N"].tolist() == py["X_total_mean_N"].tolist()
    assert t["ice.thickness"].tolist() == py["ice.thickness"].tolist()


def test_resume_and_merge_errors(out_dir):
    s1 = os.path.join(out_dir, "s1")
    assert ihi_cli("sweep", SWEEP, "-o", s1, "--shard", "1/2").returncode == 0
    first = read(os.path.join(s1, "results.csv"))
    os.remove(os.path.join(s1, "cases", "case_00002.csv"))
    r = ihi_cli("sweep", SWEEP, "-o", s1, "--shard", "1/2")
    assert r.returncode == 0 and "(1 run now, 4 done earlier, 0 failed)" in r.stdout, r.stdout
    assert read(os.path.join(s1, "results.csv")) == first
    # a missing shard, another shard in the same directory, a bad --shard
    r = ihi_cli("sweep", "merge", s1)
    assert r.returncode == 2 and "4 of 9 cases missing (the first is case 1)" in r.stderr
    r = ihi_cli("sweep", SWEEP, "-o", s1, "--shard", "2/2")
    assert r.returncode == 2 and "holds another sweep or shard" in r.stderr
    r = ihi_cli("sweep", SWEEP, "-o", s1, "--shard", "3/2")
    assert r.returncode == 2 and "--shard: '3/2'" in r.stderr


def test_a_failed_case_is_a_row(out_dir):
    sweep = os.path.join(out_dir, "bad.toml")
    with open(sweep, "w") as f:
        f.write(f'base = "{os.path.join(DATA, "straight_short.toml")}"\n[grid]\n"ice.thickness" = [0.04, -1.0]\n')
    r = ihi_cli("sweep", sweep, "-o", os.path.join(out_dir, "o"))
    # some cases failed: exit code 3, and stderr names them with the first error
    assert r.returncode == 3 and "1 failed" in r.stdout, (r.returncode, r.stdout, r.stderr)
    assert "ihi sweep: 1 of 2 case(s) failed (case_00001); the first error (case_00001): " in r.stderr, r.stderr
    t = pd.read_csv(os.path.join(out_dir, "o", "results.csv"), float_precision="round_trip")
    assert t["status"].tolist() == ["ok", "error"]
    assert "(override ice.thickness = -1): ice.thickness: " in t.loc[1, "error"] and pd.isna(t.loc[1, "X_total_mean_N"])
    # a bad sweep file: file, line and key
    with open(sweep, "w") as f:
        f.write('base = "nowhere.toml"\n[grid]\n"ice.thickness" = [0.04]\n')
    r = ihi_cli("sweep", sweep, "-o", os.path.join(out_dir, "o2"))
    assert r.returncode == 2 and f"{sweep}:1:8: base: file not found" in r.stderr, r.stderr


def test_example_sweep_files(out_dir, root):
    """examples/sweeps/: both files load; one case of each runs. The first is named relative to the
    data folder ($IHI_DATA_DIR, as an installed ihi finds <prefix>/share/ihi) from another directory."""
    for name, cases in (("thickness_speed.toml", 9), ("resistance_mc.toml", 200)):
        d = os.path.join(out_dir, name)
        if name == "thickness_speed.toml":
            r = subprocess.run([tool("IHI_CLI"), "sweep", "examples/sweeps/" + name, "-o", d, "--shard", f"1/{cases}"],
                               capture_output=True, text=True, timeout=600, cwd=out_dir, env=dict(os.environ, IHI_DATA_DIR=root))
        else:
            r = ihi_cli("sweep", os.path.join(root, "examples", "sweeps", name), "-o", d, "--shard", f"1/{cases}")
        assert r.returncode == 0, r.stderr
        assert f"1 of {cases} cases (1 run now" in r.stdout
        t = pd.read_csv(os.path.join(d, "results.csv"))
        assert len(t) == 1 and t.loc[0, "status"] == "ok" and t.loc[0, "X_total_mean_N"] < 0


def write(path, text):
    with open(path, "w") as f:
        f.write(text)
    return path


def test_every_case_failed_exits_4_and_names_the_first_error(out_dir):
    base = write(os.path.join(out_dir, "base.toml"), open(os.path.join(DATA, "straight_short.toml")).read()
                 .replace('hull = "', 'hull = "' + DATA + '/').replace(DATA + "/" + DATA, DATA))
    sweep = write(os.path.join(out_dir, "all_bad.toml"),
                  f'base = "{base}"\n[grid]\n"ice.thickness" = [-1.0, -2.0]\n')
    r = ihi_cli("sweep", sweep, "-o", os.path.join(out_dir, "o"))
    assert r.returncode == 4, (r.returncode, r.stdout, r.stderr)
    assert "2 of 2 case(s) failed (case_00000, case_00001)" in r.stderr
    assert "ice.thickness" in r.stderr


def test_sweep_keys_are_checked_before_any_case_runs(out_dir):
    base = os.path.join(DATA, "straight_short.toml")
    # a typo: one error at the sweep file's line and key, with the scenario's allowed keys
    sweep = write(os.path.join(out_dir, "typo.toml"),
                  f'base = "{base}"\n[grid]\n"ice.thicknes" = [0.03, 0.04]\n')
    out = os.path.join(out_dir, "o")
    r = ihi_cli("sweep", sweep, "-o", out)
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    assert f"{sweep}:3:18: grid.ice.thicknes: not a key of the scenario: unknown key (allowed: " in r.stderr, r.stderr
    assert "thickness" in r.stderr and not os.path.exists(out)  # nothing ran, nothing written
    # a key the base already gives in another form (speed_kn in the base, manoeuvre.speed swept)
    kn = write(os.path.join(out_dir, "kn.toml"), open(base).read().replace("speed = 0.3", "speed_kn = 0.58")
                   .replace('hull = "', 'hull = "' + DATA + "/"))
    assert "speed_kn" in open(kn).read()
    sweep = write(os.path.join(out_dir, "twice.toml"),
                  f'base = "{kn}"\n[grid]\nmanoeuvre.speed = [0.2, 0.3]\n')
    r = ihi_cli("sweep", sweep, "-o", out)
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    assert f"{sweep}:3:19: grid.manoeuvre.speed: the base scenario" in r.stderr and "given twice" in r.stderr, r.stderr
    assert not os.path.exists(out)


def test_resume_reruns_failures_and_refuses_a_changed_base(out_dir):
    base_text = open(os.path.join(DATA, "straight_short.toml")).read()
    base = write(os.path.join(out_dir, "base.toml"), base_text.replace('hull = "', 'hull = "' + DATA + "/"))
    sweep = write(os.path.join(out_dir, "s.toml"), f'base = "{base}"\n[grid]\n"ice.thickness" = [0.03, 0.04]\n'
                  '"options.breaking_factor" = [1.0, -5.0]\n')
    out = os.path.join(out_dir, "o")
    r = ihi_cli("sweep", sweep, "-o", out)
    assert r.returncode == 3, r.stderr  # the two cases with a factor of -5 fail
    t = pd.read_csv(os.path.join(out, "results.csv"))
    assert t["status"].tolist() == ["ok", "error", "ok", "error"]
    # the same command again: the failed cases run again (and fail again), the others are kept
    r = ihi_cli("sweep", sweep, "-o", out)
    assert r.returncode == 3 and "(2 run now of which 2 failed before, 2 done earlier, 2 failed)" in r.stdout, r.stdout
    # the base changes: refused, saying how to start over; nothing is touched
    before = read(os.path.join(out, "results.csv"))
    write(base, open(base).read().replace("duration = ", "# edited\nduration = "))
    r = ihi_cli("sweep", sweep, "-o", out)
    assert r.returncode == 2 and "the sweep's inputs changed since 2 of its cases ran" in r.stderr, r.stderr
    assert base in r.stderr and "--restart" in r.stderr
    assert read(os.path.join(out, "results.csv")) == before
    # a file the base names (the hull) counts too
    write(base, base_text.replace('hull = "', 'hull = "' + DATA + "/"))
    hull_copy = os.path.join(out_dir, "hull.toml")
    hull = [ln for ln in base_text.splitlines() if ln.startswith("hull = ")][0].split('"')[1]
    write(hull_copy, open(os.path.join(DATA, hull)).read())
    write(base, base_text.replace(f'hull = "{hull}"', f'hull = "{hull_copy}"'))
    r = ihi_cli("sweep", sweep, "-o", out, "--restart")
    assert r.returncode == 3, r.stderr
    write(hull_copy, open(hull_copy).read() + "\n# edited\n")
    r = ihi_cli("sweep", sweep, "-o", out)
    assert r.returncode == 2 and hull_copy in r.stderr and "(changed)" in r.stderr, r.stderr
    # --restart starts over: every case runs again
    r = ihi_cli("sweep", sweep, "-o", out, "--restart")
    assert r.returncode == 3 and "(4 run now, 0 done earlier, 2 failed)" in r.stdout, r.stdout


def test_progress_lines_when_piped(out_dir):
    r = ihi_cli("sweep", SWEEP, "-o", os.path.join(out_dir, "o"), "-j", "1")
    assert r.returncode == 0, r.stderr
    lines = [ln for ln in r.stderr.splitlines() if ln.startswith("ihi sweep: [")]
    assert len(lines) == 9, r.stderr
    assert lines[0].startswith("ihi sweep: [1/9] case_00000 ok (1/9 done, 0 failed, ")
    assert "elapsed, ~" in lines[0] and lines[-1].endswith("~00:00 left)")
    r = ihi_cli("sweep", SWEEP, "-o", os.path.join(out_dir, "q"), "-q")
    assert r.returncode == 0 and "ihi sweep: [" not in r.stderr


def test_a_failed_case_takes_new_values_and_nothing_stale_runs_again(out_dir):
    base_text = open(os.path.join(DATA, "straight_short.toml")).read().replace('hull = "', 'hull = "' + DATA + "/")
    base = write(os.path.join(out_dir, "base.toml"), base_text)
    sweep = write(os.path.join(out_dir, "s.toml"), f'base = "{base}"\n[grid]\n"ice.thickness" = [0.03, -1.0]\n')
    out = os.path.join(out_dir, "o")
    assert ihi_cli("sweep", sweep, "-o", out).returncode == 3
    # the failed case's value fixed in the sweep file: it runs again, the other is kept
    write(sweep, f'base = "{base}"\n[grid]\n"ice.thickness" = [0.03, 0.05]\n')
    r = ihi_cli("sweep", sweep, "-o", out)
    assert r.returncode == 0 and "(1 run now of which 1 failed before, 1 done earlier, 0 failed)" in r.stdout, (r.stdout, r.stderr)
    # a case that ran, given other values: refused
    write(sweep, f'base = "{base}"\n[grid]\n"ice.thickness" = [0.04, 0.05]\n')
    r = ihi_cli("sweep", sweep, "-o", out)
    assert r.returncode == 2 and "ran with other values of the sweep file" in r.stderr, r.stderr
    # every case failed because of the base: fixing the base needs no --restart (nothing is stale)
    bad = write(os.path.join(out_dir, "bad.toml"), base_text.replace("[simulation]\ndt = 0.01", "[simulation]\ndt = -1.0"))
    sweep2 = write(os.path.join(out_dir, "s2.toml"), f'base = "{bad}"\n[grid]\n"ice.thickness" = [0.03, 0.04]\n')
    out2 = os.path.join(out_dir, "o2")
    assert ihi_cli("sweep", sweep2, "-o", out2).returncode in (2, 4)
    write(bad, base_text)
    r = ihi_cli("sweep", sweep2, "-o", out2)
    assert r.returncode == 0, (r.stdout, r.stderr)


def test_speed_kn_conflict_names_the_swept_speed_among_other_keys(out_dir):
    base = os.path.join(DATA, "straight_short.toml")
    kn = write(os.path.join(out_dir, "kn.toml"), open(base).read().replace("speed = 0.3", "speed_kn = 0.58")
               .replace('hull = "', 'hull = "' + DATA + "/"))
    sweep = write(os.path.join(out_dir, "s.toml"),
                  f'base = "{kn}"\n[grid]\n"manoeuvre.speed" = [0.2, 0.3]\n"manoeuvre.duration" = [6.0]\n')
    r = ihi_cli("sweep", sweep, "-o", os.path.join(out_dir, "o"))
    assert r.returncode == 2 and f"{sweep}:3:21: grid.manoeuvre.speed: the base scenario" in r.stderr, r.stderr
