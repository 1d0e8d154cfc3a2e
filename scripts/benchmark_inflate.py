#!/usr/bin/python3
"""Benchmark of the passive inflation of the default heart (LV 2 kPa, RV
0.5 kPa, 10 load steps), P1 and P2, on 1 and 2 MPI ranks: wall time, peak
memory (resident set of the largest process) and Newton iterations.

usage: benchmark_inflate.py BUILD_DIR OUTPUT_FILE"""
import json
import os
import sys
import tempfile

from timed_run import machine, timed_run, write_table


def run(heart, ranks, degree, out):
    command = [heart, "inflate", "--out", out, "--set", f"mechanics.degree={degree}",
               "--set", "load.lv_pressure_kpa=2", "--set", "load.rv_pressure_kpa=0.5",
               "--set", "load.steps=10"]
    seconds, rss = timed_run(command, ranks)
    with open(f"{out}/summary.json") as f:
        summary = json.load(f)
    iterations = sum(s["newton_iterations"] for s in summary["steps"])
    return summary["dofs"], seconds, summary["wall_time_s"], rss, iterations


def main():
    build, output = sys.argv[1], sys.argv[2]
    heart = os.path.join(build, "heart")
    lines = [f"# heart inflate: default heart, LV 2 kPa, RV 0.5 kPa, 10 load steps",
             f"machine: {machine()}; MUMPS LU, OpenBLAS 1 thread per rank",
             "", "| degree | ranks | dofs | wall time (s) | in-program time (s) | "
             "peak memory per process (MiB) | Newton iterations |",
             "|---|---|---|---|---|---|---|"]
    with tempfile.TemporaryDirectory() as work:
        for degree in (1, 2):
            for ranks in (1, 2):
                dofs, wall, inner, rss, its = run(heart, ranks, degree, f"{work}/p{degree}n{ranks}")
                lines.append(f"| P{degree} | {ranks} | {dofs} | {wall:.1f} | {inner:.1f} | "
                             f"{rss:.0f} | {its} |")
                print(lines[-1], flush=True)
    write_table(output, lines)


if __name__ == "__main__":
    main()
