#!/usr/bin/env python3
"""The verdict over seeds, one row per sweep: the ablation table of bench/RESULTS.md.

    /usr/bin/python3 bench/verdict_table.py runs/sweep10 runs/sweep10-prior0 ...

Each argument is a `cslens sweep --out` directory (its sweep.json); prints a Markdown table with the
experiments satisfied per experiment, the grid's (tool, action), the validation set, the pull-task
structure, each evidence kind's agreement, and the recognised points' distance to the trained ones.
"""
import json
import sys


def main(dirs):
    head = ("| sweep | settings | A_X | A_Y | B_X | B_Y | experiments | grid (tool, action) | validation | "
            "pull purity | pull height LOO | latent / images / motion / execution agreement | distance / spacing |")
    print(head)
    print("|" + "---|" * (head.count("|") - 1))
    for d in dirs:
        s = json.load(open(f"{d}/sweep.json"))
        seq = {q["name"]: q for q in s["sequences"]}
        t = s["totals"]
        cells = []
        for e in ["A_X", "A_Y", "B_X", "B_Y"]:
            q = seq.get(e)
            cells.append(f"{q['satisfied']}/{q['seeds']}" if q else "–")
        exp = f"{t['experiments_satisfied']}/{t['experiment_seeds']} ({t['experiments_wilson95'][0]:.2f}-{t['experiments_wilson95'][1]:.2f})"
        grid = f"{t['grid_tool_action_correct']}/{t['grid_sequence_seeds']}"
        val = (f"{t['validation_satisfied']}/{t['validation_sequence_seeds']}"
               if t.get("validation_sequence_seeds") else "–")
        lat = s["latent"]
        pp = lat.get("pull_purity") or {}
        ph = lat.get("pull_height_loo") or {}
        ag = s.get("evidence_agreement", {})
        agree = " / ".join(
            f"{ag[k]['mean_agreement']:.2f}" if k in ag and ag[k]["mean_agreement"] is not None else "–"
            for k in ["latent", "images", "motion", "execution"])
        dists = [q["distance_relative"]["mean"] for q in s["sequences"] if q["set"] == "experiment"]
        dist = f"{sum(dists) / len(dists):.2f}" if dists else "–"
        settings = " ".join(s.get("settings", {}).get("args", [])) or "defaults"
        print(f"| {d} | {settings} | " + " | ".join(cells) +
              f" | {exp} | {grid} | {val} | {pp.get('mean', 0):.2f} ± {pp.get('sd', 0):.2f} | "
              f"{ph.get('mean', 0):.2f} ± {ph.get('sd', 0):.2f} | {agree} | {dist} |")


if __name__ == "__main__":
    main(sys.argv[1:])
