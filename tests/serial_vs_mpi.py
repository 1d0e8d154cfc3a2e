"""Runs one heart subcommand serially and under mpirun -np 2 and checks that
the two summary.json files agree: integers exactly, reals to 1e-8 relative.

usage: serial_vs_mpi.py HEART SUBCOMMAND [ARGS...]"""
import json
import math
import subprocess
import sys
import tempfile

IGNORED = {"wall_time_s", "time_split_s"}  # timings
RTOL = 1e-8


def compare(a, b, path, errors):
    if isinstance(a, dict):
        if set(a) != set(b):
            errors.append(f"{path}: keys differ: {sorted(set(a) ^ set(b))}")
        for k in set(a) & set(b):
            if k not in IGNORED:
                compare(a[k], b[k], f"{path}.{k}", errors)
    elif isinstance(a, list):
        if len(a) != len(b):
            errors.append(f"{path}: lengths {len(a)} and {len(b)}")
        for i, (x, y) in enumerate(zip(a, b)):
            compare(x, y, f"{path}[{i}]", errors)
    elif isinstance(a, float) or isinstance(b, float):
        if not math.isclose(a, b, rel_tol=RTOL, abs_tol=1e-12):
            errors.append(f"{path}: {a} (serial) vs {b} (np 2)")
    elif a != b:
        errors.append(f"{path}: {a} (serial) vs {b} (np 2)")


def count_leaves(a):
    if isinstance(a, dict):
        return sum(count_leaves(v) for k, v in a.items() if k not in IGNORED)
    if isinstance(a, list):
        return sum(count_leaves(v) for v in a)
    return 1


def run(command, out):
    subprocess.run(command + ["--out", out], check=True, stdout=subprocess.DEVNULL)
    with open(f"{out}/summary.json") as f:
        return json.load(f)


def main():
    heart, args = sys.argv[1], sys.argv[2:]
    with tempfile.TemporaryDirectory() as work:
        serial = run([heart] + args, f"{work}/serial")
        parallel = run(["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2",
                        heart] + args, f"{work}/mpi2")
    errors = []
    compare(serial, parallel, "summary", errors)
    leaves = count_leaves(serial)
    for e in errors:
        print("FAIL", e)
    print(f"{leaves - len(errors)} passed, {len(errors)} failed")
    sys.exit(1 if errors else 0)


if __name__ == "__main__":
    main()
