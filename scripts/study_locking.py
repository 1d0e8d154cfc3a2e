#!/usr/bin/python3
"""How the inflated LV (2 kPa, default `lv` geometry) moves with the bulk
modulus kappa, the displacement degree and the mesh size: LV volume and the
vertical displacement of the endocardial apex. Writes a markdown table.

usage: study_locking.py BUILD_DIR OUTPUT_FILE"""
import json
import os
import subprocess
import sys
import tempfile


def inflate(heart, out, **settings):
    command = [heart, "inflate", "--out", out, "--set", "geometry.kind=lv",
               "--set", "load.lv_pressure_kpa=2", "--set", "load.steps=8"]
    for key, value in settings.items():
        command += ["--set", f"{key.replace('__', '.')}={value}"]
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    with open(f"{out}/summary.json") as f:
        s = json.load(f)
    apex = s["apex"]["endo_deformed_mm"][2] - s["apex"]["endo_reference_mm"][2]
    return s["dofs"], s["steps"][-1]["lv_volume_ml"], apex


def main():
    heart = os.path.join(sys.argv[1], "heart")
    lines = ["# LV inflation to 2 kPa (default lv geometry, Mooney-Rivlin, sliding base)", "",
             "## Bulk modulus and degree (mesh.size_mm = 3.7)", "",
             "| kappa (kPa) | degree | dofs | LV volume (ml) | apex displacement (mm) |",
             "|---|---|---|---|---|"]
    with tempfile.TemporaryDirectory() as work:
        for kappa in (100, 1000, 10000):
            for degree in (1, 2):
                d, v, a = inflate(heart, f"{work}/k{kappa}p{degree}",
                                  material__kappa_kpa=kappa, mechanics__degree=degree)
                lines.append(f"| {kappa} | P{degree} | {d} | {v:.2f} | {a:.3f} |")
                print(lines[-1], flush=True)
        lines += ["", "## Mesh size (kappa = 1000 kPa)", "",
                  "| mesh.size_mm | degree | dofs | LV volume (ml) | apex displacement (mm) |",
                  "|---|---|---|---|---|"]
        for degree, sizes in ((1, (9, 6, 4, 3, 2.5)), (2, (9, 6, 4, 3))):
            for h in sizes:
                d, v, a = inflate(heart, f"{work}/h{h}p{degree}", mesh__size_mm=h,
                                  mechanics__degree=degree)
                lines.append(f"| {h} | P{degree} | {d} | {v:.2f} | {a:.3f} |")
                print(lines[-1], flush=True)
    with open(sys.argv[2], "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {sys.argv[2]}")


if __name__ == "__main__":
    main()
