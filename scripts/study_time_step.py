#!/usr/bin/python3
"""Time-step convergence of the default heart's beat, for each time scheme
given (time.scheme: backward-euler, two-step; time.rho_inf after a colon,
two-step:0.5) and for the displacement formulation and stabilised P1/P1:
the beat at dt = 10, 5, 2.5 and 1.25 ms (LV EF, peak LV pressure, endocardial
apex displacement). The peak pressure and the apex's largest displacement are
the vertices of the parabolas through the largest sample (of
hemodynamics.csv, of motion.h5 written every step) and its neighbours: the
largest sample alone misses the peak by up to f'' dt^2 / 8, as much as a
second-order scheme's error. The steps are nested, so the differences between successive halvings give the
observed order p = log2(|f1 - f2| / |f2 - f3|) and the Richardson value
f4 + (f4 - f3) / (2^p - 1); each dt's error against it, and the dt whose
error is 1 % of the value for the error constant of the finest pair (error
= C dt^p). The runs' figures are kept in OUTPUT_FILE.json, from which
--tabulate writes the tables again.

usage: study_time_step.py BUILD_DIR OUTPUT_FILE [SCHEME...]   (default: backward-euler)
       study_time_step.py --tabulate OUTPUT_FILE.json OUTPUT_FILE"""
import csv
import json
import math
import os
import tempfile

import h5py
import numpy as np

from convergence_study import richardson, study_main
from timed_run import machine, timed_run, write_table

STEPS_MS = [10.0, 5.0, 2.5, 1.25]
FORMULATIONS = ["displacement", "p1p1-stabilised"]
QUANTITIES = ["EF (%)", "peak LV pressure (kPa)", "apex (mm)"]


def scheme_settings(scheme):
    """--set arguments of SCHEME[:RHO_INF]."""
    name, _, rho = scheme.partition(":")
    settings = ["--set", f"time.scheme={name}"]
    return settings + (["--set", f"time.rho_inf={rho}"] if rho else [])


LV_ENDOCARDIUM = 1  # cpp/geometry/boundary_tags.h


def parabola_peak(samples):
    """The vertex of the parabola through the largest of equally spaced
    samples and its neighbours."""
    i = max(range(len(samples)), key=samples.__getitem__)
    if i == 0 or i == len(samples) - 1:
        return samples[i]
    a, b, c = samples[i - 1:i + 2]
    return b + (c - a)**2 / (8 * (2 * b - a - c))


def lv_pressures(hemodynamics):
    """The LV pressure of every step (kPa)."""
    with open(hemodynamics) as f:
        return [float(row["p_lv_kpa"]) for row in csv.DictReader(f)]


def apex_displacements(motion):
    """The displacement magnitude (mm) of the LV endocardium's lowest node
    (the default heart's long axis is z), at every frame of motion.h5."""
    with h5py.File(motion, "r") as f:
        x = f["Mesh/mesh/geometry"][:]
        facets = f["MeshTags/boundary/topology"][:]
        tags = f["MeshTags/boundary/Values"][:].ravel()
        nodes = np.unique(facets[tags == LV_ENDOCARDIUM])
        apex = nodes[np.argmin(x[nodes, 2])]
        frames = f["Function/displacement"]
        times = sorted(frames, key=lambda k: float(k.replace("_", ".")))
        return [1e3 * float(np.linalg.norm(frames[k][apex])) for k in times]


def run(heart, work, scheme, formulation, dt_ms):
    out = f"{work}/{scheme}_{formulation}_{dt_ms}"
    seconds, _ = timed_run([heart, "simulate", "--out", out, *scheme_settings(scheme),
                            "--set", f"mechanics.formulation={formulation}",
                            "--set", f"time.dt_ms={dt_ms}", "--set", "output.every=1"], 1)
    with open(f"{out}/summary.json") as f:
        s = json.load(f)
    apex = apex_displacements(f"{out}/motion.h5")
    # The same node as the summary's (whose figure is the largest sample).
    assert abs(max(apex) - s["apex_displacement_mm"]["endo"]) < 1e-9 * max(apex), out
    return {"EF (%)": s["lv"]["ef_percent"],
            "peak LV pressure (kPa)": parabola_peak(lv_pressures(f"{out}/hemodynamics.csv")),
            "apex (mm)": parabola_peak(apex)}, seconds


def measure(build, output, args):
    heart = os.path.join(build, "heart")
    runs = []
    with tempfile.TemporaryDirectory() as work:
        for scheme in args or ["backward-euler"]:
            for formulation in FORMULATIONS:
                for dt_ms in STEPS_MS:
                    figures, seconds = run(heart, work, scheme, formulation, dt_ms)
                    runs.append({"scheme": scheme, "formulation": formulation, "dt_ms": dt_ms,
                                 "figures": figures, "seconds": seconds})
                    print(runs[-1], flush=True)
    with open(output + ".json", "w") as f:
        json.dump(runs, f, indent=1)
    return runs


def one_percent_beyond(errors):
    """The dt for a 1 % error where it lies beyond the runs (an extrapolation
    would not be a measurement)."""
    return f"> {STEPS_MS[0]:g}" if all(abs(e) < 0.01 for e in errors) else "-"


def tabulate(runs, output):
    lines = ["# Time-step convergence of the default heart's beat",
             f"machine: {machine()}; serial", "",
             "| scheme | formulation | dt (ms) | " + " | ".join(QUANTITIES) + " | beat (s) |",
             "|---" * (4 + len(QUANTITIES)) + "|"]
    for r in runs:
        r.setdefault("scheme", "backward-euler")  # figures kept before the schemes
        lines.append(f"| {r['scheme']} | {r['formulation']} | {r['dt_ms']:g} | "
                     + " | ".join(f"{r['figures'][q]:.3f}" for q in QUANTITIES)
                     + f" | {r['seconds']:.1f} |")
    lines += ["", "Observed order, Richardson value, the error of each dt against it, and the "
              "dt for a 1 % error:", "",
              "| scheme | formulation | quantity | order | extrapolated | "
              + " | ".join(f"error at {dt:g} ms" for dt in STEPS_MS) + " | dt for 1 % (ms) |",
              "|---" * (6 + len(STEPS_MS)) + "|"]
    cases = dict.fromkeys((r["scheme"], r["formulation"]) for r in runs)
    for scheme, formulation in cases:
        mine = sorted((r for r in runs if (r["scheme"], r["formulation"]) == (scheme, formulation)),
                      key=lambda r: -r["dt_ms"])
        for q in QUANTITIES:
            values = [r["figures"][q] for r in mine]
            p, x = richardson(*values[-3:], 2)
            if p is None:
                # No order to extrapolate with: the errors against the finest run.
                x = values[-1]
                errors = [(v - x) / x for v in values]
                lines.append(f"| {scheme} | {formulation} | {q} | not asymptotic | "
                             f"{x:.3f} (finest run) | "
                             + " | ".join(f"{100 * e:+.2f} %" for e in errors) + " | "
                             + one_percent_beyond(errors) + " |")
                continue
            errors = [(v - x) / x for v in values]
            # error = C dt^p from the finest run
            constant = abs(errors[-1]) / STEPS_MS[-1]**p
            dt_one_percent = (0.01 / constant)**(1 / p) if constant > 0 else math.inf
            lines.append(f"| {scheme} | {formulation} | {q} | {p:.2f} | {x:.3f} | "
                         + " | ".join(f"{100 * e:+.2f} %" for e in errors) + " | "
                         + (f"{dt_one_percent:.2f}" if dt_one_percent <= STEPS_MS[0]
                            else one_percent_beyond(errors)) + " |")
    write_table(output, lines)


if __name__ == "__main__":
    study_main(measure, tabulate)
