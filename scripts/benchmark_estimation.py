#!/usr/bin/python3
"""Benchmark of the estimation on the default heart: the cost of one
evaluation of the Gauss-Newton residual with its Jacobian (a forward beat
and the tangents of every parameter) against a forward beat alone, with its
time split (forward, tangent assembly, tangent solves, optimiser), for the
paper's 3 groups and for 17 segments, on 1 and 2 MPI ranks, with each
tangent solver (estimation.tangent_solver), and peak memory.

The estimation starts at the truth with estimation.tolerance = 1, so that it
stops after one iteration: two evaluations. The machine's speed drifts by
tens of percent over minutes on a shared host, so each estimation is
bracketed by forward beats, one just before and one just after, and its
evaluation is compared with their mean. The whole paper case (its
iterations and forward beats) is in the README.

usage: benchmark_estimation.py BUILD_DIR OUTPUT_FILE [RANKS [PARAMETERS [SOLVERS]]]
       (comma-separated, default 1,2 and 3,17 and refinement,lu)"""
import itertools
import json
import os
import sys
import tempfile
import tomllib

from timed_run import machine, timed_run, write_table

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIG = os.path.join(ROOT, "meshes", "paper_estimation.toml")
SEVENTEEN = "estimation.groups=[" + ", ".join(f"[{s}]" for s in range(1, 18)) + "]"
with open(CONFIG, "rb") as config_file:
    TRUTH = tomllib.load(config_file)["active"]["segment_sigma0_kpa"][:17]  # AHA 1-17
# The paper's three groups: the other LV segments, AHA 7 and AHA 13.
GROUP_TRUTH = [TRUTH[0], TRUTH[6], TRUTH[12]]


def main():
    build, output = sys.argv[1:3]
    ranks_list = [int(r) for r in (sys.argv[3] if len(sys.argv) > 3 else "1,2").split(",")]
    cases = (sys.argv[4] if len(sys.argv) > 4 else "3,17").split(",")
    solvers = (sys.argv[5] if len(sys.argv) > 5 else "refinement,lu").split(",")
    heart = os.path.join(build, "heart")
    lines = [f"# heart estimate: default heart, {os.path.basename(CONFIG)}, dt = 5 ms, one beat",
             f"machine: {machine()}; MUMPS LU, OpenBLAS 1 thread per rank", "",
             "| parameters | ranks | tangent solver | forward beat before / after (s)"
             " | evaluation (s) | evaluation / forward beat | forward part (s)"
             " | tangent assembly (s) | tangent solves (s) | factorisations per evaluation"
             " | optimiser (s) | peak memory per process (MiB) |", "|---" * 12 + "|"]
    with tempfile.TemporaryDirectory() as work:
        timed_run([heart, "observe", "--config", CONFIG, "--out", f"{work}/obs"], 1)

        def forward_beat(ranks):
            """The time steps of a forward beat (s)."""
            timed_run([heart, "simulate", "--config", CONFIG, "--out", f"{work}/sim"], ranks)
            with open(f"{work}/sim/summary.json") as f:
                return json.load(f)["time_split_s"]["time_steps"]

        for ranks in ranks_list:
            after = None  # a bracket's last beat opens the next one
            for (name, groups, start), solver in itertools.product(
                    (("3", [], GROUP_TRUTH), ("17", [SEVENTEEN], TRUTH)), solvers):
                if name not in cases:
                    continue
                out = f"{work}/est{name}_{ranks}_{solver}"
                sets = sum((["--set", s] for s in groups), [])
                sets += ["--set", "estimation.tolerance=1",
                         "--set", f"estimation.initial_kpa={start}",
                         "--set", f"estimation.tangent_solver={solver}"]
                before = after if after is not None else forward_beat(ranks)
                _, rss = timed_run([heart, "estimate", "--config", CONFIG, *sets, "--observations",
                                    f"{work}/obs/observations.csv", "--out", out], ranks)
                after = forward_beat(ranks)
                forward = (before + after) / 2
                with open(f"{out}/estimate.json") as f:
                    e = json.load(f)
                split, n = e["time_split_s"], e["forward_beats"]
                evaluation = split["beats"] / n
                tangent = split["tangent_assembly"] + split["tangent_solve"]
                lines.append(f"| {name} | {ranks} | {solver} | {before:.1f} / {after:.1f}"
                             f" | {evaluation:.1f} | "
                             f"{evaluation / forward:.2f} | {(split['beats'] - tangent) / n:.1f} | "
                             f"{split['tangent_assembly'] / n:.1f} | {split['tangent_solve'] / n:.1f}"
                             f" | {e['factorisations'] / n:.0f} | {split['optimiser']:.3f} | {rss:.0f} |")
                print(lines[-1], flush=True)
    write_table(output, lines)


if __name__ == "__main__":
    main()
