"""ihi.run(...).to_pandas() has the columns of `ihi run`'s timeseries.csv: the same names in the
same order, for a free-less prescribed run with every optional column group switched on (drifting
ice, a non-uniform ice field, smoothed loads)."""
import os
import subprocess

import numpy as np
import pandas as pd

import ihi
from conftest import ROOT, tool

SCENARIO = os.path.join(ROOT, "validation", "ice_field", "thickness_step.toml")
# The ice drifts (ice_v*, ice_d* columns), it is not uniform (bow_ice_* columns), loads are smoothed.
OVERRIDES = {"ice_field.drift_velocity_mps": [0.01, -0.02], "output.smoothing_s": 1.0,
             "manoeuvre.duration": 6.0, "output.steady_from": 3.0}


def test_python_columns_equal_the_cli_timeseries(out_dir):
    sets = []
    for k, v in OVERRIDES.items():
        sets += ["--set", f"{k}={v}"]
    d = os.path.join(out_dir, "run")
    r = subprocess.run([tool("IHI_CLI"), "run", SCENARIO, "-o", d, "-q"] + sets, capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr
    csv = pd.read_csv(os.path.join(d, "timeseries.csv"), float_precision="round_trip")
    res = ihi.run(SCENARIO, OVERRIDES)
    df = res.to_pandas()
    assert list(df.columns) == list(csv.columns)
    assert res.columns == list(csv.columns)
    for group in ("ice_vx_mps", "ice_dy_m", "bow_ice_thickness_m", "n_stbd_fore_bending", "X_total_smoothed_N",
                  "F_total_N", "F_dir_body_deg", "F_dir_earth_deg"):
        assert group in df.columns, group
    # the same values, row for row (the file has 9 significant digits)
    assert len(df) == len(csv)
    for c in csv.columns:
        a, b = df[c].to_numpy(), csv[c].to_numpy()
        assert np.allclose(a, b, rtol=1e-8, atol=1e-9, equal_nan=True), c
