#!/usr/bin/python3
"""How firmly the fit's figures on the shared cine examination stand: `heart
fit` with its defaults, then with changes that should not matter (a
ten-thousandth more smoothing or edge force, a mesh 0.5 % finer or
coarser), each scored against the analyst's contour points. Per run, the
mean distance (mm) of each surface at end-diastole and end-systole, the
fitted mesh's quality, the tracked LV EF and both EFs by disc summation;
then each figure's range over the runs beside the issue's target. The fit
is a long chain of discrete choices (which crossing a node finds, which
slices' shifts are found, which phases are fitted stiffer), so that a change
at its start of 1e-4 moves its end by more than that: the range, not one
run, is what a figure stands on.

usage: study_fit_robustness.py BUILD_DIR DATA_FOLDER OUTPUT_FILE
       (DATA_FOLDER holds cine-patient1, as CMake's HEART_TEST_DATA)"""
import json
import os
import sys
import tempfile

from timed_run import machine, timed_run, write_table

PERTURBATIONS = [
    [],
    ["fit.smoothing_mm=0.5001"],
    ["fit.edge_force_kpa_per_mm=0.03001"],
    ["mesh.size_mm=3.68"],
    ["mesh.size_mm=3.72"],
]
SURFACES = ["lv_endocardium", "lv_epicardium", "rv_endocardium", "rv_epicardium"]
# The targets, by figure: mean mm per surface, the mesh's quality.
ASKED = {f"{surface} {phase}": 1.5 if surface == "lv_endocardium" else 2.5
         for surface in SURFACES for phase in ("ED", "ES")}
ASKED.update({"quality mean": 0.65, "quality min": 0.1})


def fit(build, data, sets, out):
    """The summary of one fit with `sets` (key=value), and its wall time (s)."""
    case = os.path.join(data, "cine-patient1")
    command = [os.path.join(build, "heart"), "fit",
               "--dicom", os.path.join(case, "dicoms", "patient1"),
               "--reference", os.path.join(case, "guidepoints", "default", "patient1"),
               "--out", out]
    for s in sets:
        command += ["--set", s]
    seconds, _ = timed_run(command, 1)
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f), seconds


def figures(summary):
    """The run's figures, by name."""
    row = {}
    for surface in SURFACES:
        row[f"{surface} ED"] = summary["distance_mm"][surface]["mean"]
        row[f"{surface} ES"] = summary["distance_mm_es"][surface]["mean"]
    row["quality mean"] = summary["quality"]["after"]["mean"]
    row["quality min"] = summary["quality"]["after"]["min"]
    row["LV EF %"] = summary["ef_percent"]["lv"]
    row["LV EF % by discs"] = summary["ef_percent_discs"]["lv"]
    row["RV EF % by discs"] = summary["ef_percent_discs"]["rv"]
    return row


def main():
    build, data, output = sys.argv[1:4]
    runs = []
    with tempfile.TemporaryDirectory() as work:
        for k, sets in enumerate(PERTURBATIONS):
            summary, seconds = fit(build, data, sets, os.path.join(work, f"fit{k}"))
            runs.append((" ".join(sets) or "defaults", figures(summary), seconds))
            print(f"{runs[-1][0]}: {seconds:.1f} s", flush=True)
    names = list(runs[0][1])
    lines = [f"`heart fit` on the shared examination, {machine()}", "",
             "| run | " + " | ".join(names) + " | wall (s) |",
             "|---" * (len(names) + 2) + "|"]
    for label, row, seconds in runs:
        lines.append(f"| {label} | " + " | ".join(f"{row[n]:.3f}" for n in names)
                     + f" | {seconds:.1f} |")
    lines += ["", "| figure | range over the runs | asked |", "|---|---|---|"]
    for n in names:
        values = [row[n] for _, row, _ in runs]
        lines.append(f"| {n} | {min(values):.3f}-{max(values):.3f} | {ASKED.get(n, '')} |")
    write_table(output, lines)


if __name__ == "__main__":
    main()
