#!/usr/bin/python3
"""Benchmark of the passive inflation of the default heart (LV 2 kPa, RV
0.5 kPa, 10 load steps), P1 and P2, on 1 and 2 MPI ranks: wall time, peak
memory (resident set of the largest process) and Newton iterations.

usage: benchmark_inflate.py BUILD_DIR OUTPUT_FILE"""
import json
import os
import re
import subprocess
import sys
import tempfile


def run(heart, ranks, degree, out):
    command = [heart, "inflate", "--out", out, "--set", f"mechanics.degree={degree}",
               "--set", "load.lv_pressure_kpa=2", "--set", "load.rv_pressure_kpa=0.5",
               "--set", "load.steps=10"]
    if ranks > 1:
        command = ["mpirun", "--allow-run-as-root", "-np", str(ranks)] + command
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    timed = subprocess.run(["/usr/bin/time", "-v"] + command, env=env, check=True,
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    rss_kb = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", timed.stderr).group(1))
    wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): ([\d:.]+)", timed.stderr).group(1)
    seconds = sum(float(p) * 60**i for i, p in enumerate(reversed(wall.split(":"))))
    with open(f"{out}/summary.json") as f:
        summary = json.load(f)
    iterations = sum(s["newton_iterations"] for s in summary["steps"])
    return summary["dofs"], seconds, summary["wall_time_s"], rss_kb / 1024, iterations


def main():
    build, output = sys.argv[1], sys.argv[2]
    heart = os.path.join(build, "heart")
    cpu = subprocess.run(["nproc"], capture_output=True, text=True).stdout.strip()
    memory = subprocess.run(["free", "-g"], capture_output=True, text=True).stdout.split()[7]
    lines = [f"# heart inflate: default heart, LV 2 kPa, RV 0.5 kPa, 10 load steps",
             f"machine: {cpu} cores, {memory} GiB; MUMPS LU, OpenBLAS 1 thread per rank",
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
    with open(output, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {output}")


if __name__ == "__main__":
    main()
