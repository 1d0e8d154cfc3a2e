"""A heart read from a file beats the same when its base plane is not normal
to z: the coarse LV of `heart mesh`, and the same mesh rotated and moved as a
rigid body (its coordinates in mesh.h5), both beat with the Robin base. The
problem is invariant under rigid motions, so the ejection fraction, the peak
LV pressure, the phases and the apex displacement magnitudes agree to
round-off and Newton's tolerance, and the fibres of the moved mesh are the
rotated fibres. The default sliding base, which holds z, is refused on the
moved mesh with an error naming the key.

usage: rotated_mesh.py HEART"""
import json
import math
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

RTOL = 1e-6
BEAT = ["--set", "time.period_ms=400", "--set", "boundary.base=robin"]


def rotation():
    """A proper rotation that takes z far from every axis: 50 deg about
    (1, 2, 3)/|(1, 2, 3)| (Rodrigues)."""
    axis = np.array([1.0, 2.0, 3.0]) / math.sqrt(14)
    a = math.radians(50)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(a) * k + (1 - math.cos(a)) * k @ k


SHIFT = np.array([0.02, -0.01, 0.03])  # m: scanner coordinates are not centred


def fibres_by_centroid(h5_file):
    """Cell centroids and f0 of the first frame of a result's .h5 file."""
    with h5py.File(h5_file, "r") as f:
        x = f["Mesh/mesh/geometry"][:]
        cells = f["Mesh/mesh/topology"][:]
        f0 = f["Function/f0/0"][:]
    return x[cells].mean(axis=1), f0


def main():
    heart = sys.argv[1]
    R = rotation()
    failures = []

    def check(ok, message):
        print(("ok   " if ok else "FAIL ") + message)
        if not ok:
            failures.append(message)

    with tempfile.TemporaryDirectory() as work:
        subprocess.run([heart, "mesh", "--set", "geometry.kind=lv", "--set", "mesh.size_mm=9",
                        "--out", f"{work}/mesh"], check=True, stdout=subprocess.DEVNULL)
        shutil.copytree(f"{work}/mesh", f"{work}/moved")
        with h5py.File(f"{work}/moved/mesh.h5", "r+") as f:
            x = f["Mesh/mesh/geometry"]
            x[...] = x[:] @ R.T + SHIFT

        summaries = {}
        for name in ("mesh", "moved"):
            subprocess.run([heart, "simulate", "--mesh", f"{work}/{name}/mesh.xdmf"] + BEAT
                           + ["--out", f"{work}/beat_{name}"], check=True, stdout=subprocess.DEVNULL)
            with open(f"{work}/beat_{name}/summary.json") as f:
                summaries[name] = json.load(f)
        a, b = summaries["mesh"], summaries["moved"]
        figures = [("lv.ef_percent", a["lv"]["ef_percent"], b["lv"]["ef_percent"]),
                   ("lv.peak_pressure_kpa", a["lv"]["peak_pressure_kpa"], b["lv"]["peak_pressure_kpa"]),
                   ("apex_displacement_mm.endo", a["apex_displacement_mm"]["endo"],
                    b["apex_displacement_mm"]["endo"]),
                   ("apex_displacement_mm.epi", a["apex_displacement_mm"]["epi"],
                    b["apex_displacement_mm"]["epi"])]
        for name, p, q in figures:
            check(math.isclose(p, q, rel_tol=RTOL),
                  f"{name}: {p!r} (as meshed) vs {q!r} (moved), relative {abs(p - q) / abs(p):.1e}")
        check(a["lv"]["phase_ms"] == b["lv"]["phase_ms"],
              f"lv.phase_ms: {a['lv']['phase_ms']} vs {b['lv']['phase_ms']}")
        # A beat that would make the comparison empty (no ejection) is no test.
        check(a["lv"]["ef_percent"] > 20 and a["apex_displacement_mm"]["endo"] > 0.1,
              f"the beat ejects ({a['lv']['ef_percent']:.1f} %) and the apex moves "
              f"({a['apex_displacement_mm']['endo']:.2f} mm)")

        # Fibres: each cell of the moved mesh against the rotated fibre of the
        # cell at the moved centroid.
        c0, f0 = fibres_by_centroid(f"{work}/beat_mesh/motion.h5")
        c1, f1 = fibres_by_centroid(f"{work}/beat_moved/motion.h5")
        moved = c0 @ R.T + SHIFT
        match = np.argmin(((c1[None, :, :] - moved[:, None, :]) ** 2).sum(axis=2), axis=1)
        distance = np.linalg.norm(c1[match] - moved, axis=1).max()
        check(distance < 1e-9 and len(set(match)) == len(match),
              f"every cell found again after the motion (largest distance {distance:.1e} m)")
        error = np.abs(f1[match] - f0 @ R.T).max()
        check(error < 1e-8, f"f0 of the moved mesh = R f0 (largest difference {error:.1e})")

        sliding = subprocess.run([heart, "simulate", "--mesh", f"{work}/moved/mesh.xdmf",
                                  "--set", "time.period_ms=400", "--out", f"{work}/sliding"],
                                 capture_output=True, text=True)
        check(sliding.returncode == 2 and "boundary.base" in sliding.stderr
              and "robin" in sliding.stderr,
              f"sliding on the moved mesh: exit {sliding.returncode}, "
              f"'{sliding.stderr.strip().splitlines()[-1] if sliding.stderr.strip() else ''}'")
    print(f"{len(figures) + 5 - len(failures)} passed, {len(failures)} failed")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
