#!/usr/bin/python3
"""Benchmark of one heart beat of the default heart (meshes/healthy.toml,
dt = 5 ms, 160 steps) on 1 and 2 MPI ranks: wall time and its split
(assembly, linear solves, 0D coupling, active law, output), Newton
iterations per step and peak memory.

usage: benchmark_beat.py BUILD_DIR CONFIG OUTPUT_FILE"""
import json
import os
import sys
import tempfile

from timed_run import machine, timed_run, write_table

SPLIT = ["assembly", "linear_solve", "coupling_0d", "active_law", "output"]


def main():
    build, config, output = sys.argv[1:4]
    heart = os.path.join(build, "heart")
    lines = [f"# heart simulate: default heart, {os.path.basename(config)}, dt = 5 ms, one beat",
             f"machine: {machine()}; MUMPS LU, OpenBLAS 1 thread per rank", "",
             "| ranks | wall time (s) | time steps (s) | " + " | ".join(SPLIT)
             + " | Newton iterations per step | peak memory per process (MiB) | LV EF (%) |",
             "|---" * (6 + len(SPLIT)) + "|"]
    with tempfile.TemporaryDirectory() as work:
        for ranks in (1, 2):
            out = f"{work}/n{ranks}"
            seconds, rss = timed_run([heart, "simulate", "--config", config, "--out", out], ranks)
            with open(f"{out}/summary.json") as f:
                s = json.load(f)
            split = s["time_split_s"]
            lines.append(f"| {ranks} | {seconds:.1f} | {split['time_steps']:.1f} | "
                         + " | ".join(f"{split[k]:.1f}" for k in SPLIT)
                         + f" | {s['newton_iterations'] / s['steps']:.2f} | {rss:.0f} | "
                         f"{s['lv']['ef_percent']:.2f} |")
            print(lines[-1], flush=True)
    write_table(output, lines)


if __name__ == "__main__":
    main()
