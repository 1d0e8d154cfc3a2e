#!/usr/bin/python3
"""Mesh convergence of the default heart, P1, stabilised P1/P1 and P2, at three
resolutions each (cell sizes in a constant ratio): the quasi-static inflation
(LV volume and endocardial apex displacement at the default loads) and the beat
(LV EF, peak LV pressure, endocardial apex displacement). Per discretisation
the observed order
p = ln(|f1 - f2| / |f2 - f3|) / ln(r) and the Richardson-extrapolated value
f3 + (f3 - f2) / (r^p - 1), where the differences shrink; then every run's
error against P2's extrapolation (else P2's finest run), with its wall time:
accuracy per second. The runs' figures are kept in OUTPUT_FILE.json, from
which --tabulate writes the tables again.

usage: study_convergence.py BUILD_DIR OUTPUT_FILE [P1_COARSEST_MM P2_COARSEST_MM]
       study_convergence.py --tabulate OUTPUT_FILE.json OUTPUT_FILE"""
import json
import math
import os
import tempfile

from convergence_study import richardson, study_main
from timed_run import machine, timed_run, write_table

RATIO = 1.35
# The discretisations: name, mechanics.formulation, mechanics.degree.
DISCRETISATIONS = [("P1", "displacement", 1), ("stabilised P1/P1", "p1p1-stabilised", 1),
                   ("P2", "displacement", 2)]
QUANTITIES = [("inflation", "LV volume (ml)"), ("inflation", "apex (mm)"),
              ("beat", "EF (%)"), ("beat", "peak LV pressure (kPa)"), ("beat", "apex (mm)")]


def run(heart, work, formulation, degree, size):
    settings = ["--set", f"mechanics.formulation={formulation}",
                "--set", f"mechanics.degree={degree}", "--set", f"mesh.size_mm={size:.3f}"]
    figures, seconds = {}, {}
    out = f"{work}/inflate_{formulation}_p{degree}_{size:.2f}"
    seconds["inflation"], _ = timed_run([heart, "inflate", "--out", out] + settings, 1)
    with open(f"{out}/summary.json") as f:
        s = json.load(f)
    apex = s["apex"]
    figures[("inflation", "LV volume (ml)")] = s["steps"][-1]["lv_volume_ml"]
    figures[("inflation", "apex (mm)")] = math.dist(apex["endo_deformed_mm"],
                                                    apex["endo_reference_mm"])
    figures["dofs"] = s["dofs"]
    out = f"{work}/beat_{formulation}_p{degree}_{size:.2f}"
    seconds["beat"], _ = timed_run([heart, "simulate", "--out", out] + settings, 1)
    with open(f"{out}/summary.json") as f:
        s = json.load(f)
    figures[("beat", "EF (%)")] = s["lv"]["ef_percent"]
    figures[("beat", "peak LV pressure (kPa)")] = s["lv"]["peak_pressure_kpa"]
    figures[("beat", "apex (mm)")] = s["apex_displacement_mm"]["endo"]
    return figures, seconds


def measure(build, output, args):
    coarsest = {1: float(args[0]) if len(args) > 0 else 5.0,
                2: float(args[1]) if len(args) > 1 else 9.0}
    heart = os.path.join(build, "heart")
    runs = []
    with tempfile.TemporaryDirectory() as work:
        for name, formulation, degree in DISCRETISATIONS:
            for k in range(3):
                size = coarsest[degree] / RATIO**k
                figures, seconds = run(heart, work, formulation, degree, size)
                runs.append({"discretisation": name, "size_mm": size, "dofs": figures.pop("dofs"),
                             "figures": {" / ".join(q): v for q, v in figures.items()},
                             "seconds": seconds})
                print(runs[-1], flush=True)
    with open(output + ".json", "w") as f:
        json.dump(runs, f, indent=1)
    return runs


def tabulate(raw, output):
    runs = {(r["discretisation"], r["size_mm"]):
            (dict({tuple(k.split(" / ")): v for k, v in r["figures"].items()}, dofs=r["dofs"]),
             r["seconds"]) for r in raw}
    lines = ["# Mesh convergence of the default heart (meshes/default.toml)",
             f"machine: {machine()}; cell sizes in the ratio {RATIO}; serial", "",
             "| discretisation | mesh.size_mm | dofs | " + " | ".join(f"{k}: {q}" for k, q in QUANTITIES)
             + " | inflation (s) | beat (s) |", "|---" * (5 + len(QUANTITIES)) + "|"]
    for (name, size), (f, s) in runs.items():
        lines.append(f"| {name} | {size:.2f} | {f['dofs']} | "
                     + " | ".join(f"{f[q]:.3f}" for q in QUANTITIES)
                     + f" | {s['inflation']:.1f} | {s['beat']:.1f} |")
    names = [name for name, _, _ in DISCRETISATIONS]
    lines += ["", "Observed order p and Richardson extrapolation per discretisation:", "",
              "| quantity | " + " | ".join(f"{n}: p | {n}: extrapolated" for n in names) + " |",
              "|---" * (1 + 2 * len(names)) + "|"]
    reference = {}
    for q in QUANTITIES:
        cells = []
        for name in names:
            values = [f[q] for (n, _), (f, _) in runs.items() if n == name]
            p, x = richardson(*values, RATIO)
            cells += ["not asymptotic", "-"] if p is None else [f"{p:.2f}", f"{x:.3f}"]
            if name == "P2":  # the reference: its extrapolation, else its finest run
                reference[q] = values[-1] if p is None else x
        lines.append(f"| {q[0]}: {q[1]} | " + " | ".join(cells) + " |")
    lines += ["", "Error of each run against the reference (P2's extrapolation, else P2's "
              "finest run), with its cost:", "",
              "| discretisation | mesh.size_mm | " + " | ".join(f"{k}: {q}" for k, q in QUANTITIES)
              + " | beat (s) |", "|---" * (3 + len(QUANTITIES)) + "|"]
    for (name, size), (f, s) in runs.items():
        errors = [f"{100 * (f[q] - reference[q]) / reference[q]:+.2f} %" for q in QUANTITIES]
        lines.append(f"| {name} | {size:.2f} | " + " | ".join(errors)
                     + f" | {s['beat']:.1f} |")
    write_table(output, lines)


if __name__ == "__main__":
    study_main(measure, tabulate)
