#!/usr/bin/python3
"""The formulations of near-incompressibility (mechanics.formulation) side by
side on the passive inflation (LV 2 kPa, RV 0.5 kPa, 10 load steps,
Mooney-Rivlin, kappa = 1000 kPa): the default lv at three mesh sizes and the
default biv, with the LV volume's error against Taylor-Hood on the finest
mesh of each geometry, the wall time and the peak memory; then a Guccione LV
with kappa = 1e4 C, where the penalty needs its load steps halved.

usage: study_formulations.py BUILD_DIR OUTPUT_FILE"""
import json
import os
import subprocess
import sys
import tempfile

from timed_run import machine, timed_run, write_table

# (name, mechanics.formulation, mechanics.degree)
FORMULATIONS = (("P1", "displacement", 1), ("P2", "displacement", 2),
                ("Taylor-Hood P2/P1", "taylor-hood", 2),
                ("stabilised P1/P1", "p1p1-stabilised", 1))
STEPS = 10


def inflate(heart, out, formulation, degree, settings):
    command = [heart, "inflate", "--out", out, "--set", f"mechanics.formulation={formulation}",
               "--set", f"mechanics.degree={degree}", "--set", f"load.steps={STEPS}"]
    for setting in settings:
        command += ["--set", setting]
    seconds, rss = timed_run(command, 1)
    with open(f"{out}/summary.json") as f:
        s = json.load(f)
    apex = s["apex"]["endo_deformed_mm"][2] - s["apex"]["endo_reference_mm"][2]
    return {"dofs": s["dofs"], "lv": s["steps"][-1]["lv_volume_ml"],
            "rv": s["steps"][-1]["rv_volume_ml"], "apex": apex, "seconds": seconds, "rss": rss,
            "steps": len(s["steps"]) - 1}


def main():
    heart = os.path.join(sys.argv[1], "heart")
    lines = ["# Formulations of near-incompressibility: inflation to LV 2 kPa, RV 0.5 kPa",
             f"machine: {machine()}; MUMPS LU, serial", "",
             "| geometry | mesh.size_mm | formulation | dofs | LV volume (ml) | error | "
             "RV volume (ml) | apex (mm) | wall time (s) | peak memory (MiB) |",
             "|---" * 10 + "|"]
    with tempfile.TemporaryDirectory() as work:
        for geometry, sizes in (("lv", (9, 6, 4.5)), ("biv", (3.7,))):
            runs = {}
            for h in sizes:
                for name, formulation, degree in FORMULATIONS:
                    runs[h, name] = inflate(heart, f"{work}/{geometry}{h}{formulation}{degree}",
                                            formulation, degree,
                                            [f"geometry.kind={geometry}", f"mesh.size_mm={h}"])
                    print(geometry, h, name, runs[h, name], flush=True)
            reference = runs[sizes[-1], "Taylor-Hood P2/P1"]["lv"]
            for (h, name), r in runs.items():
                rv = f"{r['rv']:.2f}" if geometry == "biv" else "-"
                lines.append(f"| {geometry} | {h} | {name} | {r['dofs']} | {r['lv']:.2f} | "
                             f"{100 * (r['lv'] / reference - 1):+.2f} % | {rv} | {r['apex']:.3f} | "
                             f"{r['seconds']:.1f} | {r['rss']:.0f} |")
        lines += ["", "## Guccione LV, kappa = 1e4 C (8760 kPa), mesh.size_mm = 9", "",
                  f"| formulation | load steps taken ({STEPS} without halving) | LV volume (ml) |",
                  "|---|---|---|"]
        for name, formulation, degree in FORMULATIONS:
            try:
                r = inflate(heart, f"{work}/guccione{formulation}{degree}", formulation, degree,
                            ["geometry.kind=lv", "mesh.size_mm=9", "material.law=guccione",
                             "material.kappa_kpa=8760"])
                lines.append(f"| {name} | {r['steps']} | {r['lv']:.2f} |")
            except subprocess.CalledProcessError:
                lines.append(f"| {name} | failed (Newton, halved to the floor) | - |")
            print(lines[-1], flush=True)
    write_table(sys.argv[2], lines)


if __name__ == "__main__":
    main()
