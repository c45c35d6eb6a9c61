#!/usr/bin/env python3
"""Prints a Markdown table of mean loads from ihi run directories (summary.json)."""
import json, sys

print("| run | V [m/s] | X breaking [N] | X clearing [N] | X buoyancy [N] | X total [N] | Lindqvist R [N] | RTF | us/step |")
print("|---|---|---|---|---|---|---|---|---|")
for d in sys.argv[1:]:
    j = json.load(open(d + "/summary.json"))
    L = j["loads"]
    lq = j.get("cross_check", {}).get("lindqvist_1989", {}).get("R_total_N", float("nan"))
    p = j["performance"]
    print(f"| {j['scenario']['name']} | {j['scenario']['speed_mps']:.2f} | {L['breaking']['X_N']['mean']:.2f} | "
          f"{L['clearing']['X_N']['mean']:.2f} | {L['buoyancy']['X_N']['mean']:.2f} | {L['total']['X_N']['mean']:.2f} | "
          f"{lq:.2f} | {p['real_time_factor']:.0f} | {1e6 * p['wall_time_per_step_s']:.0f} |")
