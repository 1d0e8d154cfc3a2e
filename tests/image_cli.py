"""heart image on a small simulated beat, and the synthetic round trip: the
images fitted back by heart fit.

- the truth: the volumes of the closed cavities the images show agree with
  the beat's own (its cavity forms) at every frame (to 1e-6 ml);
- the files: a DICOM series per slice and phase, NIfTI stacks whose shape,
  spacing and orientation are the plan's (the stack normal the known rotation
  of the heart's long axis), the contour points of end-diastole and
  end-systole;
- the tags: far from the heart, the static tissue's mean intensity relaxes
  as 1 - 3/4 exp(-t / T1) (the mean of the SPAMM grid is 1/4), noiseless;
- the round trip: heart fit reads the DICOM folder as a scanner's, writes
  overlays at end-diastole and at the true end-systole and the pools' label
  images (both pools on a long-axis slice), and the
  fitted surfaces, LV and RV, lie within half a pixel (mean) of the true
  ones; the
  base, which the beat holds along its normal, tracked within a pixel of
  where it was at every phase; the LV's EDV and EF against the truth's,
  and both cavities' EFs by disc summation on the short-axis slices
  against the truth's by the same rule (3 points); the NIfTI files give the
  same fit;
- the unloading: the written mesh preloaded is the fitted heart, its wall
  volume kept, the preload's share of the LV the truth's;
- the estimation from the tracking: one sigma_0 for the LV, estimated from
  the normal components of the tracked displacements (patient.toml's
  observation.components), within 25 % of the truth's 120 kPa and at least
  twice as near it as from the whole displacements (on this heart 18 % low against 42 %; on the
  default heart 3.6 % against 27 %, README);
- breath-holds: slices displaced in their planes by known shifts, found
  again by the fit (to half a pixel RMS, after the heart's own
  translation), its LV closer to the truth than without the correction;
- the same images from two ranks;
- a missing motion file, one without displacement frames or without its
  .h5, a bad key: exit code 2, a message, no result, an earlier result kept;
  a DICOM file of the images cut short, with a pixel spacing of 0, without
  its ImagePositionPatient, or overwritten and without its extension, and a
  NIfTI file without a qform or sform: heart fit's exit code 2, a message
  naming the file, no result; a cine of one grey (no blood pool): exit code
  2, a message saying so, no result.

usage: image_cli.py HEART"""
import csv
import glob
import gzip
import json
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile

from check_tally import check, in_parallel, report

MPI = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2"]
# The heart of the round trip: the 6 mm mesh, and the mechanics its figures
# were measured on (the displacement formulation by backward Euler, sigma_0 =
# 120 kPa), for the truth's beat and the fit's unloading alike. The default
# beat contracts more (EF 64 % at 6 mm), and the fit's tracked EF then
# misses its truth by 2.9 points (README, tests).
ROUND_TRIP = ["--set", "mesh.size_mm=6", "--set", "mechanics.formulation=displacement",
              "--set", "time.scheme=backward-euler", "--set", "active.sigma0_kpa=120",
              "--set", "circulation.lv_par0_kpa=11"]


def run(*args, launcher=()):
    return subprocess.run([*launcher, HEART, *args], capture_output=True, text=True)


def read_json(path):
    with open(path) as f:
        return json.load(f)


def nifti(path):
    """The header fields checked here and the voxels (float32) of a NIfTI-1 file."""
    with gzip.open(path) as f:
        data = f.read()
    dim = struct.unpack_from("<8h", data, 40)
    pixdim = struct.unpack_from("<8f", data, 76)
    offset = int(struct.unpack_from("<f", data, 108)[0])
    srow = [struct.unpack_from("<4f", data, 280 + 16 * k) for k in range(3)]
    count = 1
    for n in dim[1:dim[0] + 1]:
        count *= n
    return dim[1:dim[0] + 1], pixdim[1:dim[0] + 1], srow, struct.unpack_from(f"<{count}f", data, offset)


def truth_checks(sim, img, truth):
    # Two computations of the cavities: the images' closed surfaces and the
    # beat's cavity forms (hemodynamics.csv), of the same polyhedra: equal
    # but for the CSV's ten digits (measured 5e-8 ml).
    with open(f"{sim}/hemodynamics.csv") as f:
        beat = {round(float(r["t_s"]) * 1000): r for r in csv.DictReader(f)}
    v = truth["volumes_ml"]
    for t, lv, rv in zip(v["t_ms"], v["lv_cavity"], v["rv_cavity"]):
        row = beat[round(t)]
        check(abs(lv - float(row["v_lv_ml"])) < 1e-6 and abs(rv - float(row["v_rv_ml"])) < 1e-6,
              f"t = {t} ms: cavities {lv:.4f}, {rv:.4f} ml in the images, "
              f"{row['v_lv_ml']}, {row['v_rv_ml']} in the beat")
    beat_summary = read_json(f"{sim}/summary.json")["lv"]
    check(abs(truth["lv"]["ef_percent"] - beat_summary["ef_percent"]) < 0.01,
          f"EF {truth['lv']['ef_percent']} in the images, {beat_summary['ef_percent']} in the beat")

    frames = len(v["t_ms"])
    series = sorted(glob.glob(f"{img}/cine/*"))
    check(len(series) == 9 and all(len(glob.glob(f"{s}/*.dcm")) == frames for s in series),
          f"{len(series)} cine series, expected 9 of {frames} files")
    check(len(glob.glob(f"{img}/tagged/*/*.dcm")) == 9 * frames, "tagged series")
    es = truth["lv"]["es_frame"]
    check(sorted(os.listdir(f"{img}/reference")) == ["GPFile_000.txt", f"GPFile_{es:03d}.txt"],
          f"reference files {os.listdir(img + '/reference')}")

    images = truth["images"]
    shape, spacing, srow, _ = nifti(f"{img}/nifti/cine_sax.nii.gz")
    n = images["pixels"]
    check(list(shape) == [n, n, 6, frames], f"cine stack of shape {shape}")
    dt = (v["t_ms"][-1] - v["t_ms"][0]) / (frames - 1) / 1000
    check(all(abs(a - b) < 1e-4 for a, b in zip(spacing, [images["pixel_mm"], images["pixel_mm"],
                                                           images["slice_spacing_mm"], dt])),
          f"cine stack spacing {spacing}")
    # The stack's normal (third column of the sform over its spacing, RAS) is
    # the rotated long axis (the mesh's z), LPS to RAS flipping x and y.
    m = truth["transform"]["matrix"]
    axis = [-m[0][2], -m[1][2], m[2][2]]
    normal = [srow[k][2] / images["slice_spacing_mm"] for k in range(3)]
    check(abs(abs(sum(a * b for a, b in zip(axis, normal))) - 1) < 1e-5,
          f"stack normal {normal}, rotated long axis {axis}")



def tag_fading(work, sim):
    """Static tissue in a noiseless tagged stack's corner, 40 pixels of 1.4 mm
    (7 tag periods of 8 mm: the grid's samples there average 1/4 exactly):
    I = 100 (1 - 3/4 exp(-t / T1))."""
    out = f"{work}/noiseless"
    result = run("image", "--motion", f"{sim}/motion.xdmf", "--set", "image.noise=0", "--set",
                 "image.short_axis_slices=2", "--set", "image.long_axis_slices=0", "--out", out)
    check(result.returncode == 0, f"noiseless images failed: {result.stderr}")
    if result.returncode:
        return
    t = read_json(f"{out}/truth.json")["volumes_ml"]["t_ms"]
    (n, _, _, frames), _, _, voxels = nifti(f"{out}/nifti/tagged_sax.nii.gz")
    for frame in range(frames):
        base = frame * 2 * n * n  # the first slice of the frame
        mean = sum(voxels[base + i + j * n] for j in range(40) for i in range(40)) / 1600
        expected = 100 * (1 - 0.75 * math.exp(-(t[frame] - t[0]) / 950))
        check(abs(mean - expected) < 1e-3,
              f"frame {frame}: static tissue {mean:.4f}, expected {expected:.4f}")


def round_trip(work, img, truth):
    """The fit of the DICOM folder against the truth; its end-diastolic
    distances from the truth (None if it failed)."""
    out = f"{work}/fit"
    result = run("fit", *ROUND_TRIP, "--dicom", f"{img}/cine", "--reference", f"{img}/reference",
                 "--out", out)
    check(result.returncode == 0, f"the fit of the synthetic images failed: {result.stderr}")
    if result.returncode:
        return
    fit = read_json(f"{out}/summary.json")
    check(fit["images"] == {"short_axis": 6, "long_axis": 3, "phases": len(truth["volumes_ml"]["t_ms"]),
                            "end_diastole_phase": 0}, f"images read {fit['images']}")
    for phase in ("ed", "es"):
        check(len(glob.glob(f"{out}/overlay_*_{phase}.png")) == 9, f"overlays at {phase}")
    check(fit["end_systole_phase"] == truth["lv"]["es_frame"],
          f"end-systole at phase {fit['end_systole_phase']}, truth {truth['lv']['es_frame']}")
    # The label images: the LV pool on the stack's middle slices at every phase.
    (n, m, _, phases), _, _, labels = nifti(f"{out}/pools/sax_03.nii.gz")
    check(phases == len(truth["volumes_ml"]["t_ms"]) and len(glob.glob(f"{out}/pools/*.nii.gz")) == 9
          and all(1 in labels[p * n * m:(p + 1) * n * m] for p in range(phases)),
          "pool label images")
    # The long-axis slice through the RV: both pools at end-diastole.
    both = []
    for path in sorted(glob.glob(f"{out}/pools/lax_*.nii.gz")):
        (n, m, _, _), _, _, labels = nifti(path)
        both.append(1 in labels[:n * m] and 2 in labels[:n * m])
    check(any(both), f"the LV and RV pools on no long-axis slice at end-diastole ({both})")
    half_pixel = truth["images"]["pixel_mm"] / 2
    fitted, placed = fit["distance_mm"], fit["placement_distance_mm"]
    # Each surface nearer the truth than the placement left it, and within
    # the half pixel.
    for surface in ("lv_endocardium", "lv_epicardium", "rv_endocardium", "rv_epicardium"):
        check(fitted[surface]["mean"] < min(placed[surface]["mean"], half_pixel),
              f"{surface}: {fitted[surface]['mean']:.2f} mm from the truth (half a pixel: "
              f"{half_pixel}), {placed[surface]['mean']:.2f} after the placement")
    # The beat's base slides in its plane (boundary.base = "sliding" holds
    # its normal displacement at zero): the base tracked by block matching
    # stays within a pixel of where it was.
    descent = fit["base_descent_mm"]
    check(len(descent) == phases and max(abs(d) for d in descent) < 2 * half_pixel,
          f"the base, held in the beat, tracked as descending by {descent} mm")
    unloading(work, out, fit)
    edv = fit["volumes_ml"]["lv_cavity"][0]
    # The 3 % and 3 points are for the default heart (-1.4 %, -0.4
    # point); this 6 mm heart's coarser mesh gives -2.5 % and -0.5 points.
    check(abs(edv / truth["lv"]["edv_ml"] - 1) < 0.04, f"EDV {edv:.1f} ml, truth {truth['lv']['edv_ml']:.1f}")
    ef = fit["ef_percent"]["lv"]
    check(abs(ef - truth["lv"]["ef_percent"]) < 2, f"LV EF {ef:.1f} %, truth {truth['lv']['ef_percent']:.1f}")
    # By disc summation on the short-axis slices, the truth's cavities by the
    # same rule: the 3 points.
    for cavity in ("lv", "rv"):
        ef, expected = fit["ef_percent_discs"][cavity], truth["ef_percent_discs"][cavity]
        check(abs(ef - expected) < 3, f"{cavity} EF by disc summation {ef:.1f} %, truth {expected:.1f}")
    return fitted


def estimation_from_tracking(work):
    """One sigma_0 for the LV from the round trip's tracked displacements:
    their normal components, and the whole vectors."""
    out, errors = f"{work}/fit", {}
    for components in ("normal", "vector"):
        result = run("estimate", "--config", f"{out}/patient.toml", "--mesh", f"{out}/mesh.xdmf",
                     "--observations", f"{out}/observations.csv",
                     "--set", f'observation.components="{components}"',
                     "--set", "estimation.groups=[[" + ", ".join(map(str, range(1, 18))) + "]]",
                     "--set", "estimation.tolerance=1e-3", "--out", f"{work}/estimate_{components}")
        check(result.returncode == 0, f"the estimation from the {components} components failed: "
                                      f"{result.stderr}")
        if result.returncode:
            return
        sigma0 = read_json(f"{work}/estimate_{components}/estimate.json")["sigma0_kpa"][0]
        errors[components] = abs(sigma0 / 120 - 1)
    check(errors["normal"] < 0.25 and errors["normal"] < 0.5 * errors["vector"],
          f"sigma_0 {100 * errors['normal']:.1f} % from the truth by the normal components, "
          f"{100 * errors['vector']:.1f} % by the whole displacements")


def incompressible_tracking(work, img, truth):
    """The tracking by a nearly incompressible model (fit.track_poisson =
    0.49) keeps the wall's volume as the beat's wall keeps it: at every
    phase its change from end-diastole within 3 % of the truth's (2.5 % on
    this heart, whose wall changes by 2.4 %; with the default Poisson's
    ratio, 0.3, the tracked wall strays by 8.6 %)."""
    out = f"{work}/fit_incompressible"
    result = run("fit", *ROUND_TRIP, "--set", "fit.track_poisson=0.49", "--dicom", f"{img}/cine",
                 "--out", out)
    check(result.returncode == 0, f"the incompressible tracking failed: {result.stderr}")
    if result.returncode:
        return
    wall = read_json(f"{out}/summary.json")["volumes_ml"]["myocardium"]
    true_wall = truth["volumes_ml"]["myocardium"]
    check(len(wall) == len(true_wall)
          and max(abs(w / wall[0] - t / true_wall[0]) for w, t in zip(wall, true_wall)) < 0.03,
          f"tracked wall volumes {wall} ml, truth {true_wall} ml")


def nifti_fit(work, img):
    """The end-diastolic fit of the same images from their NIfTI files: its
    distances from the truth (None if it failed)."""
    out = f"{work}/fit_nifti"
    result = run("fit", *ROUND_TRIP, "--set", "fit.track_iterations=0", "--nifti",
                 *sorted(glob.glob(f"{img}/nifti/cine_*.nii.gz")), "--reference",
                 f"{img}/reference", "--out", out)
    check(result.returncode == 0, f"the fit of the NIfTI images failed: {result.stderr}")
    return read_json(f"{out}/summary.json")["distance_mm"] if result.returncode == 0 else None


def same_fit(from_dicom, from_nifti):
    """The NIfTI files give the DICOM files' fit, but for the DICOM's 16-bit
    rounding and NIfTI's single-precision geometry."""
    for surface in from_dicom:
        check(abs(from_nifti[surface]["mean"] - from_dicom[surface]["mean"]) < 0.05,
              f"{surface}: {from_nifti[surface]['mean']:.3f} mm from NIfTI, "
              f"{from_dicom[surface]['mean']:.3f} from DICOM")


def unloading(work, out, fit):
    """The written mesh is the unloaded heart: one step of a beat on it,
    whose preload inflates it, starts from the fitted cavities; the wall
    keeps its volume (the near-incompressible law); and the preload adds to
    the LV the share of its volume that it adds to the truth's generic heart
    (whose beat the images show), up to what the fitted shape does not share
    with it."""
    ed = {c: fit["volumes_ml"][f"{c}_cavity"][0] for c in ("lv", "rv")}
    unloaded = fit["unloading"]["volumes_ml"]
    step = run("simulate", "--config", f"{out}/patient.toml", "--mesh", f"{out}/mesh.xdmf",
               "--set", f"time.period_ms={fit['beat']['dt_ms']!r}", "--out", f"{work}/beat_unloaded")
    check(step.returncode == 0, f"a beat on the unloaded mesh failed: {step.stderr}")
    if step.returncode == 0:
        preloaded = read_json(f"{work}/beat_unloaded/summary.json")["preload_volumes_ml"]
        for c in ("lv", "rv"):
            check(abs(preloaded[c] / ed[c] - 1) < 5e-3,
                  f"{c}: the unloaded heart preloaded holds {preloaded[c]:.2f} ml, the fitted {ed[c]:.2f}")
    wall = fit["volumes_ml"]["myocardium"][0]
    check(abs(unloaded["myocardium"] / wall - 1) < 5e-3,
          f"myocardium {unloaded['myocardium']:.2f} ml unloaded, {wall:.2f} fitted")
    generic = run("mesh", *ROUND_TRIP, "--out", f"{work}/generic")
    check(generic.returncode == 0, f"heart mesh failed: {generic.stderr}")
    if generic.returncode == 0:
        reference = read_json(f"{work}/generic/summary.json")["volumes_ml"]["lv_cavity"]
        preloaded = read_json(f"{work}/sim/summary.json")["preload_volumes_ml"]["lv"]
        truth, found = 1 - reference / preloaded, 1 - unloaded["lv_cavity"] / ed["lv"]
        check(abs(found - truth) < 0.02,
              f"the preload adds {100 * found:.1f} % of the fitted LV, {100 * truth:.1f} % of the truth's")


def affine_refinement(work, img):
    """The affine refinement of the placement (off by default) brings the
    placed heart closer to the truth, the same map on one rank and on two.
    The model keeps the generic RV, the shape the truth was made from, so
    that the map is what differs."""
    found = {}
    for name, launcher in (("serial", ()), ("np2", MPI)):
        out = f"{work}/fit_affine_{name}"
        result = run("fit", *ROUND_TRIP, "--set", "fit.affine_iterations=100", "--set",
                     "fit.iterations=0",
                     "--set", "fit.rv_width_from_pools=false",
                     "--dicom", f"{img}/cine", "--reference", f"{img}/reference", "--out", out,
                     launcher=launcher)
        check(result.returncode == 0, f"the fit with the affine refinement ({name}) failed: {result.stderr}")
        if result.returncode:
            return
        found[name] = read_json(f"{out}/summary.json")
    fit = found["serial"]
    check(fit["transform"]["affine_refinement"]["applied"], "the affine refinement was not applied")
    for surface in ("lv_endocardium", "rv_endocardium"):
        placed, refined = fit["placement_distance_mm"][surface]["mean"], fit["affine_distance_mm"][surface]["mean"]
        check(refined < 0.8 * placed, f"{surface}: {refined:.2f} mm after the affine refinement, "
              f"{placed:.2f} after the placement")
    a, b = (found[n]["transform"]["affine_refinement"]["matrix"] for n in ("serial", "np2"))
    check(all(abs(x - y) < 1e-9 for ra, rb in zip(a, b) for x, y in zip(ra, rb)),
          f"affine matrix {a} serially, {b} on 2 ranks")


def breath_holds(work, sim):
    """Slices displaced by 3 mm breath-holds (each along its row and column):
    the fit finds the shifts and its LV comes closer to the truth."""
    img = f"{work}/img_shifted"
    result = run("image", "--motion", f"{sim}/motion.xdmf", "--set", "image.breath_hold_mm=3",
                 "--out", img)
    check(result.returncode == 0, f"heart image with breath-holds failed: {result.stderr}")
    if result.returncode:
        return
    truth = read_json(f"{img}/truth.json")
    fits = {}
    for rounds in (0, 8):
        out = f"{work}/fit_shifted_{rounds}"
        result = run("fit", *ROUND_TRIP, "--set", "fit.track_iterations=0", "--set",
                     f"fit.shift_rounds={rounds}", "--dicom", f"{img}/cine", "--reference",
                     f"{img}/reference", "--out", out)
        check(result.returncode == 0, f"the fit with {rounds} shift rounds failed: {result.stderr}")
        if result.returncode:
            return
        fits[rounds] = read_json(f"{out}/summary.json")
    # Where the whole heart lies is not in the shifts: compare them after
    # the translation T of the heart that matches them best, the found shift
    # of slice k against P_k (true_k - T) (P_k: onto its plane).
    found = {s["slice"]: s["shift"] for s in fits[8]["deformable"]["slice_shifts_mm"] if s["found"]}
    shifted = [s for s in truth["slice_shifts_mm"] if s["slice"] in found]
    check(len(shifted) >= 7, f"shifts found on {len(shifted)} of 9 slices")

    def project(s, v):
        along = sum(a * b for a, b in zip(v, s["normal"]))
        return [a - along * b for a, b in zip(v, s["normal"])]

    # Normal equations of T: sum P_k T = sum (P_k true_k - found_k).
    m = [[sum((i == j) - s["normal"][i] * s["normal"][j] for s in shifted) for j in range(3)]
         for i in range(3)]
    r = [sum(project(s, s["shift"])[i] - found[s["slice"]][i] for s in shifted) for i in range(3)]
    det = lambda a: (a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
                     - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
                     + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]))
    T = [det([[r[i] if c == k else m[i][c] for c in range(3)] for i in range(3)]) / det(m)
         for k in range(3)]  # Cramer's rule
    errors, sizes = [], []
    for s in shifted:
        expected = project(s, [a - b for a, b in zip(s["shift"], T)])
        errors.append(sum((a - b) ** 2 for a, b in zip(expected, found[s["slice"]])))
        sizes.append(sum(a * a for a in expected))
    rms, size = math.sqrt(sum(errors) / len(errors)), math.sqrt(sum(sizes) / len(sizes))
    # Found to half a pixel (0.45 mm of 3.8 today).
    pixel = truth["images"]["pixel_mm"]
    check(rms < 0.5 * pixel, f"slice shifts of {size:.2f} mm RMS found to {rms:.2f} mm "
          f"(half a pixel: {pixel / 2} mm)")
    lv = [fits[r]["distance_mm"]["lv_endocardium"]["mean"] for r in (0, 8)]
    check(lv[1] < lv[0] and lv[1] < pixel,
          f"LV endocardium {lv[0]:.2f} mm without the shifts' correction, {lv[1]:.2f} with it")


def damaged_dicom(work, img):
    """The cine's DICOM folder with one file cut short, with a pixel spacing
    of 0, or overwritten and without the .dcm extension (which files of
    scanners often lack): heart fit names the file and what is wrong."""
    def expect_fit_error(name, message, damage, extension=True):
        folder = f"{work}/{name}"
        shutil.copytree(f"{img}/cine", folder)
        damaged = sorted(glob.glob(f"{folder}/cine_sax_02/*.dcm"))[3]
        with open(damaged, "rb") as f:
            data = bytearray(f.read())
        with open(damaged, "wb") as f:
            f.write(damage(data))
        if not extension:
            os.rename(damaged, damaged[:-len(".dcm")])
            damaged = damaged[:-len(".dcm")]
        out = f"{work}/{name}_fit"
        result = run("fit", "--dicom", folder, "--out", out)
        check(result.returncode == 2, f"{name}: exit code {result.returncode}, expected 2")
        check(os.path.basename(damaged) in result.stderr and message in result.stderr,
              f"{name}: message {result.stderr!r} lacks the file or {message!r}")
        check(not os.path.exists(f"{out}/summary.json"), f"{name}: left a summary.json")

    def zero_spacing(data):
        # PixelSpacing (0028,0030): its length after "DS" (explicit VR) or
        # right after the tag (implicit VR, as heart image writes).
        at = data.find(struct.pack("<HH", 0x28, 0x30))
        explicit = bytes(data[at + 4:at + 6]).isalpha()
        length = struct.unpack("<H" if explicit else "<I",
                               data[at + 6:at + 8] if explicit else data[at + 4:at + 8])[0]
        data[at + 8:at + 8 + length] = b"0\\0".ljust(length)
        return data

    def unplaced(data):
        # ImagePositionPatient (0020,0032) renamed (0020,0031), a tag no
        # reader knows: the file no longer says where its slice lies.
        at = data.find(struct.pack("<HH", 0x20, 0x32))
        data[at:at + 4] = struct.pack("<HH", 0x20, 0x31)
        return data

    expect_fit_error("truncated_dicom", "is truncated", lambda data: data[:len(data) // 2])
    expect_fit_error("unplaced_dicom", "ImagePositionPatient (0020|0032) is missing", unplaced)
    expect_fit_error("zero_spacing_dicom", "PixelSpacing (0028|0030) is not positive",
                     zero_spacing)
    expect_fit_error("overwritten_dicom", "not readable DICOM and were left out",
                     lambda data: b"not an image\n" * 100, extension=False)


def blank_cine(work, img):
    """The cine with every pixel of every slice alike: no blood pool to find,
    and heart fit says so."""
    folder = f"{work}/blank"
    shutil.copytree(f"{img}/cine", folder)
    for path in glob.glob(f"{folder}/*/*.dcm"):
        with open(path, "rb") as f:
            data = bytearray(f.read())
        at = data.rfind(struct.pack("<HH", 0x7FE0, 0x10))  # Pixel Data, implicit VR
        length = struct.unpack("<I", data[at + 4:at + 8])[0]
        data[at + 8:at + 8 + length] = struct.pack("<H", 100) * (length // 2)
        with open(path, "wb") as f:
            f.write(data)
    out = f"{work}/blank_fit"
    result = run("fit", "--dicom", folder, "--out", out)
    check(result.returncode == 2 and "no round blood pool" in result.stderr,
          f"blank cine: exit code {result.returncode}, message {result.stderr!r}")
    check(not os.path.exists(f"{out}/summary.json"), "blank cine: left a summary.json")


def unoriented_nifti(work, img):
    """A NIfTI cine whose header has neither a qform nor an sform (both codes
    0) does not say where its slices lie: heart fit refuses it."""
    with gzip.open(f"{img}/nifti/cine_sax.nii.gz") as f:
        data = bytearray(f.read())
    struct.pack_into("<2h", data, 252, 0, 0)  # qform_code, sform_code
    path = f"{work}/unoriented.nii.gz"
    with gzip.open(path, "wb") as f:
        f.write(data)
    out = f"{work}/unoriented_fit"
    result = run("fit", "--nifti", path, "--out", out)
    check(result.returncode == 2 and "has no orientation" in result.stderr
          and "unoriented.nii.gz" in result.stderr,
          f"unoriented NIfTI: exit code {result.returncode}, message {result.stderr!r}")
    check(not os.path.exists(f"{out}/summary.json"), "unoriented NIfTI: left a summary.json")


def bad_inputs(work, sim, img):
    def expect_error(name, message, *args):
        out = f"{work}/{name}"
        result = run("image", *args, "--out", out)
        check(result.returncode == 2, f"{name}: exit code {result.returncode}, expected 2")
        check(message in result.stderr, f"{name}: message {result.stderr!r} lacks {message!r}")
        check(not os.path.exists(f"{out}/truth.json"), f"{name}: left a truth.json")

    expect_error("missing", "does not exist", "--motion", f"{work}/nowhere.xdmf")
    os.makedirs(f"{work}/no_h5")
    shutil.copy(f"{sim}/motion.xdmf", f"{work}/no_h5/")
    expect_error("no_h5", "is missing", "--motion", f"{work}/no_h5/motion.xdmf")
    with open(f"{sim}/motion.xdmf") as f:
        text = f.read()
    start = text.index('<Grid Name="displacement" GridType="Collection"')
    end = text.index('<Grid Name="fibre_stress"')
    with open(f"{sim}/still.xdmf", "w") as f:
        f.write(text[:start] + text[end:])
    expect_error("still", "without the grid 'displacement'", "--motion", f"{sim}/still.xdmf")
    expect_error("bad_key", "image.samples", "--motion", f"{sim}/motion.xdmf", "--set",
                 "image.samples=0")
    damaged_dicom(work, img)
    blank_cine(work, img)
    unoriented_nifti(work, img)
    # A failed run into an earlier result leaves it as it was.
    before = read_json(f"{img}/truth.json")
    result = run("image", "--motion", f"{work}/nowhere.xdmf", "--out", img)
    check(result.returncode == 2 and read_json(f"{img}/truth.json") == before,
          "a failed run changed the earlier result")


def main(work):
    sim, img = f"{work}/sim", f"{work}/img"
    result = run("simulate", *ROUND_TRIP, "--set", "output.every=8", "--out", sim)
    check(result.returncode == 0, f"the beat failed: {result.stderr}")
    result = run("image", "--motion", f"{sim}/motion.xdmf", "--out", img)
    check(result.returncode == 0, f"heart image failed: {result.stderr}")
    if result.returncode == 0:
        truth = read_json(f"{img}/truth.json")
        truth_checks(sim, img, truth)

        def tags_breath_holds_tracking_and_nifti():
            tag_fading(work, sim)
            breath_holds(work, sim)
            incompressible_tracking(work, img, truth)
            return nifti_fit(work, img)

        # Serial runs in two lanes, on the two cores the test holds; then
        # the runs on two ranks.
        def round_trip_and_estimation():
            fitted = round_trip(work, img, truth)
            if fitted:
                estimation_from_tracking(work)
            return fitted

        from_dicom, from_nifti = in_parallel(round_trip_and_estimation,
                                             tags_breath_holds_tracking_and_nifti)
        if from_dicom and from_nifti:
            same_fit(from_dicom, from_nifti)
        affine_refinement(work, img)
        # Two ranks image their slices in turn: the same pixels.
        result = run("image", "--motion", f"{sim}/motion.xdmf", "--out", f"{work}/img2",
                     launcher=MPI)
        check(result.returncode == 0, f"heart image on 2 ranks failed: {result.stderr}")
        if result.returncode == 0:
            for name in ("cine_sax", "tagged_lax_02"):
                check(nifti(f"{img}/nifti/{name}.nii.gz")[3] == nifti(f"{work}/img2/nifti/{name}.nii.gz")[3],
                      f"{name}: other pixels on 2 ranks")
        bad_inputs(work, sim, img)
    return report()


if __name__ == "__main__":
    HEART = sys.argv[1]
    with tempfile.TemporaryDirectory() as work:
        sys.exit(main(work))
