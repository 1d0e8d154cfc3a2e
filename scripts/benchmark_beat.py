#!/usr/bin/python3
"""Benchmark of one heart beat of the default heart (CONFIG, e.g.
meshes/healthy.toml, dt = 5 ms, 160 steps) on 1 and 2 MPI ranks, for the
displacement formulation and stabilised P1/P1 with MUMPS, and stabilised P1/P1
with GMRES and its block preconditioner: wall time and its split (assembly,
linear solves, 0D coupling, active law, output), Newton iterations per step,
time per Newton iteration and peak memory. With SIZES (mesh.size_mm, comma-
separated) the same at each size, the scale of the heart; CASES and RANKS
narrow the runs (CASES as formulation:solver, comma-separated).

usage: benchmark_beat.py BUILD_DIR CONFIG OUTPUT_FILE [SIZES [CASES [RANKS]]]"""
import itertools
import json
import os
import sys
import tempfile

from timed_run import machine, timed_run, write_table

SPLIT = ["assembly", "linear_solve", "coupling_0d", "active_law", "output"]
# mechanics.formulation, solver.linear
CASES = [("displacement", "mumps"), ("p1p1-stabilised", "mumps"), ("p1p1-stabilised", "gamg")]


def main():
    build, config, output = sys.argv[1:4]
    sizes = sys.argv[4].split(",") if len(sys.argv) > 4 else [None]
    cases = [tuple(c.split(":")) for c in sys.argv[5].split(",")] if len(sys.argv) > 5 else CASES
    ranks_list = [int(r) for r in sys.argv[6].split(",")] if len(sys.argv) > 6 else [1, 2]
    heart = os.path.join(build, "heart")
    lines = [f"# heart simulate: default heart, {os.path.basename(config)}, dt = 5 ms, one beat",
             f"machine: {machine()}; OpenBLAS 1 thread per rank", "",
             "| formulation | solver | ranks | nodes | dofs | wall time (s) | time steps (s) | "
             + " | ".join(SPLIT) + " | Newton iterations per step | time per Newton iteration (s) "
             "| peak memory per process (MiB) | LV EF (%) |",
             "|---" * (12 + len(SPLIT)) + "|"]
    with tempfile.TemporaryDirectory() as work:
        for size, (formulation, linear), ranks in itertools.product(sizes, cases, ranks_list):
            out = f"{work}/{formulation}_{linear}_n{ranks}_{size}"
            sets = ["--set", f"mechanics.formulation={formulation}", "--set", f"solver.linear={linear}"]
            if size is not None:
                sets += ["--set", f"mesh.size_mm={size}"]
            seconds, rss = timed_run([heart, "simulate", "--config", config, "--out", out, *sets],
                                     ranks)
            with open(f"{out}/summary.json") as f:
                s = json.load(f)
            split = s["time_split_s"]
            lines.append(f"| {formulation} | {linear} | {ranks} | {s['nodes']} | {s['dofs']} | {seconds:.1f} | "
                         f"{split['time_steps']:.1f} | "
                         + " | ".join(f"{split[k]:.1f}" for k in SPLIT)
                         + f" | {s['newton_iterations'] / s['steps']:.2f} | "
                         f"{split['time_steps'] / s['newton_iterations']:.4f} | {rss:.0f} | "
                         f"{s['lv']['ef_percent']:.2f} |")
            print(lines[-1], flush=True)
    write_table(output, lines)


if __name__ == "__main__":
    main()
