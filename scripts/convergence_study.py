"""What the convergence studies share: the observed order and Richardson
extrapolation of three results, and their command line (measure, or
tabulate the kept figures again)."""
import json
import math
import sys


def richardson(f1, f2, f3, ratio):
    """Observed order and extrapolated value of three results, coarse to fine,
    whose resolutions are in the constant `ratio`; None where the differences
    do not shrink (not yet asymptotic)."""
    d1, d2 = f2 - f1, f3 - f2
    if d2 == 0 or d1 * d2 <= 0 or abs(d2) >= abs(d1):
        return None, None
    p = math.log(abs(d1) / abs(d2)) / math.log(ratio)
    return p, f3 + d2 / (ratio**p - 1)


def study_main(measure, tabulate):
    """`BUILD_DIR OUTPUT_FILE [ARGS...]`: tabulate(measure(build, output, args),
    output); `--tabulate OUTPUT_FILE.json OUTPUT_FILE`: the tables again from
    the kept figures."""
    if sys.argv[1] == "--tabulate":
        with open(sys.argv[2]) as f:
            tabulate(json.load(f), sys.argv[3])
        return
    build, output = sys.argv[1:3]
    tabulate(measure(build, output, sys.argv[3:]), output)
