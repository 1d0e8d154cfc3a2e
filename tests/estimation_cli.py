"""heart observe and heart estimate on a coarse LV, the paper's experiment in
small: three groups (AHA 7 and 13 weakened), 18 random nodes plus one per
group, every 10 ms.

- no noise: every group recovered to 0.01 % in at most 8 iterations;
- 15 % noise: the noise inferred from the final residual within 5 % of the
  noise added, and every group within 3 reported standard deviations of the
  truth;
- the same estimate serially and on two ranks (to 1e-6);
- killed with SIGKILL in the middle of an iteration, no estimate.json is left,
  and --resume reaches the uninterrupted answer (to 1e-10), the killed run's
  staging folder gone;
- stopped by estimation.max_iterations before it converged: an error, no
  estimate.json, a new run refused there, and --resume with more iterations
  allowed reaches the uninterrupted answer (to 1e-10), its checkpoint then
  gone;
- stopped by a beat whose Newton fails (a budget of 8 iterations, no
  halving): an error saying so, no estimate.json, the checkpoint of the
  iteration before it kept, and --resume with Newton's default budget
  reaches the uninterrupted answer (to 1e-10);
- normal components (observation.components = "normal", what edges in
  images measure): from every surface node, the groups recovered to 0.01 %;
  of a point inside the wall, an error naming it and no estimate.json;
- a smoothness prior (estimation.smoothing) so strong that it leaves no
  difference between neighbouring groups gives the estimate of one group
  for the whole LV (to 1e-3) and its standard deviation (to 1 %), from the
  9 neighbouring pairs of segments that the three groups part;
- observations from end-diastole (as images measure them): each point's
  displacements differ from those from the reference by one vector at every
  time (the preload's, not zero), the LV volume changes from the volumes by
  one constant (the preloaded volume), and the groups are recovered from the
  displacements to 0.01 %.

usage: estimation_cli.py HEART"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

from check_tally import check, in_parallel, report
from csv_rows import csv_rows

CASE = ["--set", "geometry.kind=lv", "--set", "mesh.size_mm=9", "--set", "time.period_ms=400",
        "--set", "active.segment_sigma0_kpa=[120, 120, 120, 120, 120, 120, 69, 120, 120, 120, "
                 "120, 120, 34, 120, 120, 120, 120, 80]",
        "--set", "estimation.groups=[[1, 2, 3, 4, 5, 6, 8, 9, 10, 11, 12, 14, 15, 16, 17], [7], [13]]",
        "--set", "estimation.initial_kpa=[51]"]
TRUTH = [120, 69, 34]
MPI = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2"]


def heart(*args, launcher=()):
    subprocess.run([*launcher, HEART, *args], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)


def estimate(work, name, observations, *options, launcher=()):
    heart("estimate", *CASE, *options, "--observations", f"{observations}/observations.csv",
          "--out", f"{work}/{name}", launcher=launcher)
    with open(f"{work}/{name}/estimate.json") as f:
        return json.load(f)


def read_rows(observations):
    """{(x, y, z): {t: (ux, uy, uz)}} of an observations.csv."""
    points = {}
    for t, *v in csv_rows(f"{observations}/observations.csv"):
        points.setdefault(tuple(v[:3]), {})[t] = v[3:]
    return points


def from_end_diastole(work):
    origin = ["--set", "observation.origin=end-diastole"]
    heart("observe", *CASE, *origin, "--out", f"{work}/from_ed")
    reference, ed = read_rows(f"{work}/clean"), read_rows(f"{work}/from_ed")
    check(reference.keys() == ed.keys(), "other points observed from end-diastole")
    largest_preload = 0
    for x, series in reference.items():
        offsets = [[a - b for a, b in zip(u, ed[x][t])] for t, u in series.items()]
        spread = max(abs(o[c] - offsets[0][c]) for o in offsets for c in range(3))
        check(spread <= 1e-9, f"point {x}: the origin moves by {spread} mm over the beat")
        largest_preload = max(largest_preload, max(map(abs, offsets[0])))
    check(largest_preload > 0.1, f"the preload moves no point by more than {largest_preload} mm")
    # The volumes: from end-diastole, the same curves less one constant.
    volumes_only = ["--set", "observation.volumes=true", "--set", "observation.displacements=false"]
    heart("observe", *CASE, *volumes_only, "--out", f"{work}/volumes")
    heart("observe", *CASE, *volumes_only, *origin, "--out", f"{work}/volume_changes")
    curves = [[row[1] for row in csv_rows(f"{work}/{name}/volumes.csv")]
              for name in ("volumes", "volume_changes")]
    offsets = [a - b for a, b in zip(*curves)]
    check(len(offsets) > 10 and max(offsets) - min(offsets) <= 1e-9 and offsets[0] > 1,
          f"the LV volume's origin: {min(offsets)} to {max(offsets)} ml")
    recovered = estimate(work, "from_ed_estimate", f"{work}/from_ed", *origin)
    for j, (s, t) in enumerate(zip(recovered["sigma0_kpa"], TRUTH)):
        check(abs(s - t) <= 1e-4 * t, f"from end-diastole, group {j + 1}: {s} kPa for {t}")


def normal_components(work):
    normal = ["--set", 'observation.components="normal"']
    heart("observe", *CASE, "--set", "observation.surfaces=true", "--out", f"{work}/surfaces")
    recovered = estimate(work, "normal_estimate", f"{work}/surfaces", *normal)
    for j, (s, t) in enumerate(zip(recovered["sigma0_kpa"], TRUTH)):
        check(abs(s - t) <= 1e-4 * t, f"normal components, group {j + 1}: {s} kPa for {t}")
    # One value per observed row: the rows of the surface nodes' file.
    rows = sum(len(series) for series in read_rows(f"{work}/surfaces").values())
    check(recovered["observed_components"] == "normal" and recovered["observed_values"] == rows,
          f"{recovered['observed_values']} {recovered['observed_components']} values of {rows} rows")
    # A point halfway through the wall at the equator (the LV's endocardium
    # and epicardium have semi-axes of 25 and 35 mm there).
    with open(f"{work}/mid_wall.csv", "w") as f:
        f.write("t_ms,x_mm,y_mm,z_mm,ux_mm,uy_mm,uz_mm\n10,30,0,0,0.1,0,0\n")
    off = subprocess.run([HEART, "estimate", *CASE, *normal, "--observations",
                          f"{work}/mid_wall.csv", "--out", f"{work}/normal_off"],
                         capture_output=True, text=True)
    check(off.returncode != 0 and "(30.000, 0.000, 0.000) mm is" in off.stderr
          and "from the heart's surface" in off.stderr
          and not os.path.exists(f"{work}/normal_off/estimate.json"),
          f"normal components of a point inside the wall: exit {off.returncode}, {off.stderr!r}")


def noiseless(work):
    """The estimate from the clean observations (the others' reference)."""
    clean = estimate(work, "clean_estimate", f"{work}/clean")
    iterations = clean["iterations"][-1]["iteration"]
    check(iterations <= 8, f"no noise: {iterations} iterations")
    for j, (s, t) in enumerate(zip(clean["sigma0_kpa"], TRUTH)):
        check(abs(s - t) <= 1e-4 * t, f"no noise, group {j + 1}: {s} kPa for {t}")
    check(clean["truth_kpa"] == TRUTH, f"truth read back as {clean['truth_kpa']}")
    return clean


def noisy(work):
    noisy = estimate(work, "noisy_estimate", f"{work}/noisy")
    # The standard deviations scale with the noise the estimate infers from
    # its residual: it must be the noise the observer added (|r|^2 / (m - n)
    # of some 2,000 values is within a few percent of it).
    with open(f"{work}/noisy/truth.json") as f:
        added = json.load(f)["noise_std_mm"]
    inferred = noisy["noise_std_estimated"]
    check(abs(inferred / added - 1) <= 0.05,
          f"15 % noise: {inferred} mm inferred from the residual, {added} mm added")
    for j, (s, sd, t) in enumerate(zip(noisy["sigma0_kpa"], noisy["std_kpa"], TRUTH)):
        check(abs(s - t) <= 3 * sd, f"15 % noise, group {j + 1}: {s} +- {sd} kPa for {t}")


def smoothed(work):
    all_lv = "estimation.groups=[[1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17]]"
    one_group = estimate(work, "one_group", f"{work}/clean", "--set", all_lv)
    one, one_std = one_group["sigma0_kpa"][0], one_group["std_kpa"][0]
    smooth = estimate(work, "smoothed", f"{work}/clean", "--set", "estimation.smoothing=1e4")
    # (1, 7), (7, 8), (7, 12), (7, 13); (8, 13), (12, 13), (13, 14), (13, 16), (13, 17).
    check(smooth["smoothing_pairs"] == 9, f"{smooth['smoothing_pairs']} neighbouring pairs")
    check(abs(one - TRUTH[1]) > 0.1 * TRUTH[1], f"one group's estimate {one} kPa is AHA 7's truth")
    for j, (s, sd) in enumerate(zip(smooth["sigma0_kpa"], smooth["std_kpa"])):
        check(abs(s - one) <= 1e-3 * one, f"smoothed, group {j + 1}: {s} kPa, one group {one}")
        # The prior's rows in the covariance: the merged groups' uncertainty
        # is the one group's.
        check(abs(sd - one_std) <= 0.01 * one_std,
              f"smoothed, group {j + 1}: std {sd} kPa, one group's {one_std}")


def clean_estimate_command(work, out):
    """heart estimate from the clean observations into `out`."""
    return [HEART, "estimate", *CASE, "--observations", f"{work}/clean/observations.csv",
            "--out", out]


def resumed(command, out, clean, how):
    """Runs `command` with --resume into `out` and checks that it reaches the
    uninterrupted answer `clean` (to 1e-10); its estimate.json."""
    subprocess.run(command + ["--resume"], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    with open(f"{out}/estimate.json") as f:
        result = json.load(f)
    for j, (a, b) in enumerate(zip(clean["sigma0_kpa"], result["sigma0_kpa"])):
        check(abs(a - b) <= 1e-10 * abs(a), f"group {j + 1}: {a} uninterrupted, {b} {how}")
    return result


def killed_and_resumed(work, clean):
    """SIGKILL while the third iteration runs, then resume."""
    out = f"{work}/killed"
    command = clean_estimate_command(work, out)
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 300
    while time.time() < deadline and process.poll() is None:
        try:
            with open(f"{out}/checkpoint.json") as f:
                if json.load(f)["iterations"][-1]["iteration"] >= 2:
                    break
        except (OSError, ValueError, KeyError):
            pass
        time.sleep(0.1)
    time.sleep(1.0)
    killed = process.poll() is None
    process.send_signal(signal.SIGKILL)
    process.wait()
    check(killed, "the estimation ended before it could be killed")
    check(not os.path.exists(f"{out}/estimate.json"), "a killed run left estimate.json")
    result = resumed(command, out, clean, "resumed")
    # The killed run's staging folder went with the resumed one.
    left = [name for name in os.listdir(out) if name.startswith(".incomplete")]
    check(not left, f"the killed run's staging folders left: {left}")
    check(len(result["iterations"]) == len(clean["iterations"]),
          f"{len(result['iterations'])} iterations resumed, {len(clean['iterations'])} not")


def stopped_and_continued(work, clean):
    out = f"{work}/stopped"
    command = clean_estimate_command(work, out)
    stopped = subprocess.run(command + ["--set", "estimation.max_iterations=2"],
                             capture_output=True, text=True)
    check(stopped.returncode == 1 and "did not converge in 2 iterations" in stopped.stderr
          and not os.path.exists(f"{out}/estimate.json"),
          f"stopped after 2 iterations: exit {stopped.returncode}, {stopped.stderr!r}")
    afresh = subprocess.run(command, capture_output=True, text=True)
    check(afresh.returncode == 2 and "holds an unfinished estimation" in afresh.stderr,
          f"a new run over the unfinished one: exit {afresh.returncode}, {afresh.stderr!r}")
    continued = resumed(command, out, clean, "continued")
    check(len(continued["iterations"]) == len(clean["iterations"]),
          f"{len(continued['iterations'])} iterations continued, {len(clean['iterations'])} not")
    check(not os.path.exists(f"{out}/checkpoint.json"), "a finished estimation left its checkpoint")


def failed_and_resumed(work, clean):
    """A beat whose Newton fails after the first iteration, then --resume with
    Newton's default budget."""
    out = f"{work}/failed"
    command = clean_estimate_command(work, out)
    # 8 iterations and no halving carry the beat at the start, 51 kPa, but
    # not the one at the first step's sigma_0, near the truth.
    failed = subprocess.run(command + ["--set", "solver.max_iterations=8",
                                       "--set", "time.max_halvings=0"],
                            capture_output=True, text=True)
    check(failed.returncode == 1 and "Newton did not converge in 8 iterations" in failed.stderr
          and "keeps the iteration before it" in failed.stderr
          and not os.path.exists(f"{out}/estimate.json"),
          f"Newton failing: exit {failed.returncode}, {failed.stderr!r}")
    with open(f"{out}/checkpoint.json") as f:
        kept = json.load(f)["iterations"]
    check([i["sigma0_kpa"] for i in kept] == [clean["iterations"][0]["sigma0_kpa"]],
          f"the checkpoint keeps {kept}, not the first iteration")
    resumed(command, out, clean, "resumed with Newton's default budget")


def on_two_ranks(work, clean):
    parallel = estimate(work, "clean_estimate_np2", f"{work}/clean", launcher=MPI)
    for j, (a, b) in enumerate(zip(clean["sigma0_kpa"], parallel["sigma0_kpa"])):
        check(abs(a - b) <= 1e-6 * abs(a), f"group {j + 1}: {a} serially, {b} on 2 ranks")


def main(work):
    # Serial runs in two lanes, on the two cores the test holds.
    in_parallel(lambda: heart("observe", *CASE, "--out", f"{work}/clean"),
                lambda: heart("observe", *CASE, "--set", "observation.noise=0.15",
                              "--out", f"{work}/noisy"))

    def noiseless_then_killed():
        clean = noiseless(work)
        killed_and_resumed(work, clean)
        stopped_and_continued(work, clean)
        failed_and_resumed(work, clean)
        smoothed(work)
        return clean

    def noisy_then_from_end_diastole():
        noisy(work)
        from_end_diastole(work)
        normal_components(work)

    clean, _ = in_parallel(noiseless_then_killed, noisy_then_from_end_diastole)
    on_two_ranks(work, clean)


if __name__ == "__main__":
    HEART = sys.argv[1]
    with tempfile.TemporaryDirectory() as work:
        main(work)
    sys.exit(report())
