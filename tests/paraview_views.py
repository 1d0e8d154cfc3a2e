"""The ParaView views of every field file, opened with ParaView itself.

Runs `heart mesh`, `heart inflate` and `heart simulate` on a coarse LV (a
short beat), serially and on two ranks, and writes what each view must show:
the frames (one per time written: the beat's steps / output.every, the load
steps + 1, or one), the arrays, and the mesh's nodes and cells from
summary.json (XDMFFile writes each node and cell once, by its owner, so two
ranks give the same counts). Then paraview_check.py, run by pvbatch, opens
them and compares. Exit code 77 (skipped) where ParaView or xvfb-run is
absent.

usage: paraview_views.py HEART"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

COARSE = ["--set", "geometry.kind=lv", "--set", "mesh.size_mm=9"]
BEAT = ["--set", "time.period_ms=200", "--set", "output.every=4"]  # 40 steps of 5 ms
INFLATE = ["--set", "load.steps=3"]
MPI = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2"]
CELL_FIELDS = ["segment", "layer", "level", "f0", "s0", "n0", "depth"]
SKIP = 77


def heart(launcher, *args):
    subprocess.run([*launcher, HEART, *args], check=True, stdout=subprocess.DEVNULL)


def summary(directory):
    with open(f"{directory}/summary.json") as f:
        return json.load(f)


def cases(work, name, launcher):
    """The runs of one launcher, and what each of their views must show."""
    out = f"{work}/{name}"
    heart(launcher, "mesh", *COARSE, "--out", f"{out}/mesh")
    mesh = f"{out}/mesh/mesh.xdmf"
    heart(launcher, "inflate", "--mesh", mesh, *INFLATE, "--out", f"{out}/inflate")
    heart(launcher, "simulate", "--mesh", mesh, *BEAT, "--out", f"{out}/beat")
    m = summary(f"{out}/mesh")
    counts = {"points": m["nodes"], "cells": m["cells"]}
    steps = summary(f"{out}/beat")["steps"]
    return [
        dict(file=f"{out}/mesh/mesh_paraview.xdmf", source=mesh, frames=1, point_arrays=[],
             cell_arrays=CELL_FIELDS, picture=f"{out}/mesh.png", colour="segment", **counts),
        dict(file=f"{out}/mesh/boundary_paraview.xdmf", source=mesh, frames=1, point_arrays=[],
             cell_arrays=["boundary"], points=m["nodes"], cells=None,
             picture=f"{out}/boundary.png", colour="boundary"),
        dict(file=f"{out}/inflate/displacement_paraview.xdmf",
             source=f"{out}/inflate/displacement.xdmf", frames=3 + 1,
             point_arrays=["displacement"], cell_arrays=CELL_FIELDS,
             picture=f"{out}/inflate.png", colour="depth", **counts),
        dict(file=f"{out}/beat/motion_paraview.xdmf", source=f"{out}/beat/motion.xdmf",
             frames=steps // 4, point_arrays=["displacement"],
             cell_arrays=CELL_FIELDS + ["fibre_stress", "electrical_input"],
             picture=f"{out}/beat.png", colour="fibre_stress", **counts),
    ]


def main(work):
    if not (shutil.which("pvbatch") and shutil.which("xvfb-run")):
        print("SKIP: ParaView's pvbatch or xvfb-run is not installed "
              "(Debian packages python3-paraview and xvfb)")
        return SKIP
    expected = cases(work, "serial", []) + cases(work, "mpi2", MPI)
    with open(f"{work}/expected.json", "w") as f:
        json.dump(expected, f, indent=1)
    check = os.path.join(os.path.dirname(os.path.abspath(__file__)), "paraview_check.py")
    # A clean environment for pvbatch: not the MPI variables of a launcher.
    env = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_"))}
    return subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1024x768x24", "pvbatch", check,
                           f"{work}/expected.json"], env=env).returncode


if __name__ == "__main__":
    HEART = sys.argv[1]
    with tempfile.TemporaryDirectory() as work:
        sys.exit(main(work))
