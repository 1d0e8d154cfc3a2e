#!/usr/bin/python3
"""Time-step convergence of the default heart's beat (backward Euler), for the
displacement formulation and stabilised P1/P1: the beat at dt = 10, 5, 2.5
and 1.25 ms (LV EF, peak LV pressure, endocardial apex displacement). The
steps are nested, so the differences between successive halvings give the
observed order p = log2(|f1 - f2| / |f2 - f3|) and the Richardson value
f4 + (f4 - f3) / (2^p - 1); each dt's error against it, and the dt whose
error is 1 % of the value for the error constant of the finest pair (error
= C dt^p). The runs' figures are kept in OUTPUT_FILE.json, from which
--tabulate writes the tables again.

usage: study_time_step.py BUILD_DIR OUTPUT_FILE
       study_time_step.py --tabulate OUTPUT_FILE.json OUTPUT_FILE"""
import json
import math
import os
import tempfile

from convergence_study import richardson, study_main
from timed_run import machine, timed_run, write_table

STEPS_MS = [10.0, 5.0, 2.5, 1.25]
FORMULATIONS = ["displacement", "p1p1-stabilised"]
QUANTITIES = ["EF (%)", "peak LV pressure (kPa)", "apex (mm)"]


def run(heart, work, formulation, dt_ms):
    out = f"{work}/{formulation}_{dt_ms}"
    seconds, _ = timed_run([heart, "simulate", "--out", out,
                            "--set", f"mechanics.formulation={formulation}",
                            "--set", f"time.dt_ms={dt_ms}",
                            "--set", f"output.every={int(10 / dt_ms)}"], 1)
    with open(f"{out}/summary.json") as f:
        s = json.load(f)
    return {"EF (%)": s["lv"]["ef_percent"],
            "peak LV pressure (kPa)": s["lv"]["peak_pressure_kpa"],
            "apex (mm)": s["apex_displacement_mm"]["endo"]}, seconds


def measure(build, output, args):
    heart = os.path.join(build, "heart")
    runs = []
    with tempfile.TemporaryDirectory() as work:
        for formulation in FORMULATIONS:
            for dt_ms in STEPS_MS:
                figures, seconds = run(heart, work, formulation, dt_ms)
                runs.append({"formulation": formulation, "dt_ms": dt_ms, "figures": figures,
                             "seconds": seconds})
                print(runs[-1], flush=True)
    with open(output + ".json", "w") as f:
        json.dump(runs, f, indent=1)
    return runs


def tabulate(runs, output):
    lines = ["# Time-step convergence of the default heart's beat (backward Euler)",
             f"machine: {machine()}; serial", "",
             "| formulation | dt (ms) | " + " | ".join(QUANTITIES) + " | beat (s) |",
             "|---" * (3 + len(QUANTITIES)) + "|"]
    for r in runs:
        lines.append(f"| {r['formulation']} | {r['dt_ms']:g} | "
                     + " | ".join(f"{r['figures'][q]:.3f}" for q in QUANTITIES)
                     + f" | {r['seconds']:.1f} |")
    lines += ["", "Observed order, Richardson value, the error of each dt against it, and the "
              "dt for a 1 % error:", "",
              "| formulation | quantity | order | extrapolated | "
              + " | ".join(f"error at {dt:g} ms" for dt in STEPS_MS) + " | dt for 1 % (ms) |",
              "|---" * (5 + len(STEPS_MS)) + "|"]
    for formulation in FORMULATIONS:
        mine = sorted((r for r in runs if r["formulation"] == formulation),
                      key=lambda r: -r["dt_ms"])
        for q in QUANTITIES:
            values = [r["figures"][q] for r in mine]
            p, x = richardson(*values[-3:], 2)
            if p is None:
                lines.append(f"| {formulation} | {q} | not asymptotic | - | "
                             + " | ".join("-" for _ in STEPS_MS) + " | - |")
                continue
            errors = [(v - x) / x for v in values]
            # error = C dt^p from the finest run
            constant = abs(errors[-1]) / STEPS_MS[-1]**p
            dt_one_percent = (0.01 / constant)**(1 / p) if constant > 0 else math.inf
            lines.append(f"| {formulation} | {q} | {p:.2f} | {x:.3f} | "
                         + " | ".join(f"{100 * e:+.2f} %" for e in errors)
                         + f" | {dt_one_percent:.2f} |")
    write_table(output, lines)


if __name__ == "__main__":
    study_main(measure, tabulate)
