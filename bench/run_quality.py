#!/usr/bin/env python3
"""The quality of `cslens reproduce` runs, one row per run: the CAE, MTRNN and verdict measures
that issue 14 holds a faster default to (bench/RESULTS.md, "Speed").

    /usr/bin/python3 bench/run_quality.py [--cslens build/cli/cslens] runs/a runs/b ...

Per run directory R (a finished `cslens reproduce --out R`), measured with cslens itself:
  training / unknown frames  PSNR of the CAE's reconstruction of world.h5 / eval.h5 (`decode --json`)
  box X / box Y              median object-centroid error of the reconstruction on eval.h5's frames
                             and the frames where the object was lost (of those where it is visible)
  held-out                   the CAE's held-out PSNR after its last epoch (cae.h5 /history)
  joint RMSE                 closed-loop generation from each trained Cs(0) against the recorded joints
                             (`generate --features`), mean and max over the 36 sequences
  final frame                the generated final frame's object centroid error (`generate --dataset`):
                             sequences where the object was found, the mean and the largest error
  verdict                    Table II's experiments, the grid and the validation tasks satisfied
  train-cae                  the CAE's training time (sum of cae.h5's epoch seconds)
Prints a Markdown table and a last row with the means (counts summed).
"""
import json
import math
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np


def cslens_json(cslens, args):
    out = subprocess.run([cslens, *args, "--json"], check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def measure(cslens, r):
    train = cslens_json(cslens, ["decode", "--cae", f"{r}/cae.h5", "--dataset", f"{r}/world.h5"])
    unknown = cslens_json(cslens, ["decode", "--cae", f"{r}/cae.h5", "--dataset", f"{r}/eval.h5"])
    with tempfile.TemporaryDirectory() as tmp:
        gen = cslens_json(cslens, ["generate", "--model", f"{r}/model.h5", "--features", f"{r}/features.h5",
                                   "--dataset", f"{r}/world.h5", "--cae", f"{r}/cae.h5", "--out", f"{tmp}/g.h5"])
    with h5py.File(f"{r}/cae.h5", "r") as f:
        held = float(f["history/holdout_loss"][-1])
        seconds = float(np.sum(f["history/seconds"][:]))
        epochs = len(f["history/seconds"])
    verdict = json.load(open(f"{r}/verdict.json"))
    counts = {}
    for q in verdict["sequences"]:
        n, ok = counts.get(q["set"], (0, 0))
        counts[q["set"]] = (n + 1, ok + bool(q["satisfied"]))
    objs = unknown.get("objects", {})
    box = {k: (objs[k]["median_centroid_error_px"], objs[k]["lost_frames"]) for k in ("box X", "box Y") if k in objs}
    errs = [e for e in gen["final_centroid_error_px"] if e is not None and math.isfinite(e)]
    rmse = gen["joint_rmse_rad"]
    return {
        "run": r, "epochs": epochs, "train_psnr": train["psnr_db"], "unknown_psnr": unknown["psnr_db"],
        "heldout_psnr": 10 * math.log10(1 / held), "box": box, "rmse_mean": float(np.mean(rmse)),
        "rmse_max": float(np.max(rmse)), "found": len(errs), "sequences": len(gen["final_centroid_error_px"]),
        "final_max": max(errs) if errs else float("nan"), "final_sum": float(sum(errs)), "counts": counts,
        "cae_seconds": seconds,
    }


def row(m):
    # the median is infinite (JSON null) when the object is lost in more than half of the frames
    box = " / ".join((f"{m['box'][k][0]:.2f} px" if m["box"][k][0] is not None else "inf") + f" ({m['box'][k][1]})"
                     for k in ("box X", "box Y") if k in m["box"])
    c = m["counts"]
    cnt = " / ".join(f"{c.get(s, (0, 0))[1]} of {c.get(s, (0, 0))[0]}" for s in ("experiment", "grid", "validation"))
    return (f"| {m['run']} | {m['epochs']} | {m['train_psnr']:.2f} dB | {m['unknown_psnr']:.2f} dB | "
            f"{m['heldout_psnr']:.2f} dB | {box} | {m['rmse_mean']:.4f} / {m['rmse_max']:.4f} rad | "
            f"{m['found']} of {m['sequences']}, {final_mean(m):.2f} / {m['final_max']:.2f} px | {cnt} | "
            f"{m['cae_seconds']:.0f} s |")


def final_mean(m):  # the mean error over the sequences whose final frame shows the object
    return m["final_sum"] / m["found"] if m["found"] else float("nan")


def main(argv):
    cslens = "build/cli/cslens"
    if len(argv) >= 2 and argv[0] == "--cslens":
        cslens, argv = argv[1], argv[2:]
    if not argv:
        sys.exit(__doc__)
    for r in argv:
        for f in ("cae.h5", "world.h5", "eval.h5", "model.h5", "features.h5", "verdict.json"):
            if not os.path.exists(f"{r}/{f}"):
                sys.exit(f"{r}/{f}: missing (not a finished `cslens reproduce --out {r}`)")
    print("| run | CAE epochs | training frames | unknown frames | held-out | box X / box Y median (lost) | "
          "joint RMSE mean / max | final frame (found; error mean / max) | experiments / grid / validation | train-cae |")
    print("|" + "---|" * 10)
    ms = [measure(cslens, r) for r in argv]
    for m in ms:
        print(row(m))
    if len(ms) > 1:
        mean = lambda k: float(np.mean([m[k] for m in ms]))
        epochs = sorted({m["epochs"] for m in ms})
        tot = {"run": "mean", "epochs": epochs[0] if len(epochs) == 1 else "–", "found": sum(m["found"] for m in ms),
               "sequences": sum(m["sequences"] for m in ms), "final_max": max((m["final_max"] for m in ms if math.isfinite(m["final_max"])), default=float("nan")),
               "final_sum": sum(m["final_sum"] for m in ms),
               "rmse_max": max(m["rmse_max"] for m in ms), "box": {}, "counts": {}}
        for k in ("train_psnr", "unknown_psnr", "heldout_psnr", "rmse_mean", "cae_seconds"):
            tot[k] = mean(k)
        for k in ("box X", "box Y"):
            if all(k in m["box"] for m in ms):
                medians = [m["box"][k][0] for m in ms]  # None: infinite (lost in most frames), and so the mean
                tot["box"][k] = (None if None in medians else float(np.mean(medians)), sum(m["box"][k][1] for m in ms))
        for s in ("experiment", "grid", "validation"):
            tot["counts"][s] = (sum(m["counts"].get(s, (0, 0))[0] for m in ms), sum(m["counts"].get(s, (0, 0))[1] for m in ms))
        print(row(tot).replace("| mean |", "| **mean** (final frame: over all sequences; box: mean of medians, lost summed) |", 1))


if __name__ == "__main__":
    main(sys.argv[1:])
