"""Runs a heart command under /usr/bin/time (serially or with mpirun) and
reports its wall time and the peak memory of its largest process; shared by
the benchmark scripts."""
import os
import re
import subprocess

# The OpenBLAS kernels for this CPU, as scripts/setup.sh chooses them.
CORE = subprocess.run(["bash", os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                            "openblas_core.sh")],
                      capture_output=True, text=True, check=True).stdout.strip()


def timed_run(command, ranks):
    """Wall time (s) and peak resident memory of the largest process (MiB)."""
    if ranks > 1:
        command = ["mpirun", "--allow-run-as-root", "-np", str(ranks)] + command
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    if CORE:
        env["OPENBLAS_CORETYPE"] = CORE
    timed = subprocess.run(["/usr/bin/time", "-v"] + command, env=env, check=True,
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    rss_kb = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", timed.stderr).group(1))
    wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): ([\d:.]+)", timed.stderr).group(1)
    seconds = sum(float(p) * 60**i for i, p in enumerate(reversed(wall.split(":"))))
    return seconds, rss_kb / 1024


def machine():
    """'N cores, M GiB, OpenBLAS kernels K'."""
    cpu = subprocess.run(["nproc"], capture_output=True, text=True).stdout.strip()
    memory = subprocess.run(["free", "-g"], capture_output=True, text=True).stdout.split()[7]
    return f"{cpu} cores, {memory} GiB, OpenBLAS kernels {CORE or 'of its own choice'}"


def write_table(output, lines):
    """Writes the benchmark's lines to `output`."""
    with open(output, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {output}")
