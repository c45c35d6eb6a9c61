#!/usr/bin/env python3
"""Markdown tables of mean loads and channel widths from ihi run directories (summary.json).
Usage: matrix_table.py DIR...   (each DIR an `ihi run` output)"""
import json, math, sys

print("| run | V [m/s] | drift [deg] | r [deg/s] | X [N] | Y [N] | N [N m] | X breaking [N] | N breaking [N m] | channel width mean / min / max [m] |")
print("|---|---|---|---|---|---|---|---|---|---|")
for d in sys.argv[1:]:
    j = json.load(open(d + "/summary.json"))
    L, c, k = j["loads"], j["channel"], j["kinematics"]
    print(f"| {j['scenario']['name']} | {j['scenario']['speed_mps']:.2f} | {math.degrees(k['drift_rad']):.1f} | "
          f"{math.degrees(k['r_radps']):.3f} | {L['total']['X_N']['mean']:.2f} | {L['total']['Y_N']['mean']:.2f} | "
          f"{L['total']['N_Nm']['mean']:.2f} | {L['breaking']['X_N']['mean']:.2f} | {L['breaking']['N_Nm']['mean']:.2f} | "
          f"{c['width_mean_m']:.3f} / {c['width_min_m']:.3f} / {c['width_max_m']:.3f} |")
