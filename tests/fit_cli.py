"""heart fit on the shared cine examination, measured against its analyst's
contours, and its bad inputs.

- the fitted heart: mesh quality mean >= 0.65 and min >= 0.1 (the issue's
  bound for a fitted mesh), the written (unloaded) mesh's quality as reported
  (computed here from mesh.h5) and its minimum >= 0.1, its LV endocardium
  within 1.5 mm and its LV epicardium within 2.5 mm (means, the issue's
  targets) of the analyst's end-diastolic contour points and of the
  end-systolic ones, every surface closer to them than after the placement
  alone, an overlay per slice at end-diastole and end-systole, a label image
  of the pools per slice;
- the tracking: the base's descent from end-diastole within 3 mm RMS of the
  analyst's mitral valve points' over the 25 phases; the LV's
  end-diastolic volume and ejection fraction by disc summation on the
  short-axis slices against the analyst's contours' by the same rule
  (within 2 x 1.5 mm / radius, 5 points); 25 phases, observations
  of the surface nodes and the volumes
  from the first phase at the 24 later ones, on the time grid of
  patient.toml: its cycle the
  mean of the slices' R-R intervals and its times the slices' mean phase
  times (both read here from the DICOM headers);
- the same figures on two ranks (to 1e-6), and a beat on the fitted mesh
  with patient.toml: an ejection, the heart held (its surface nodes' mean
  displacement under 1 cm at every time, the wall's shortening included; the
  generic heart's weak base springs let it swing by 25 cm);
- the estimation on the examination's own observations: one Gauss-Newton
  iteration of one sigma_0 for the LV lowers the misfit;
- a tracking too soft for the examination: the phases it folds fitted
  again, stiffer, and the tracking completed;
- a guide-point fit (the model pulled to the analyst's end-diastolic points):
  their distance from about 7 mm after the placement to under 1.25 mm, and
  the summary's scores (points, mean, median, p95 per surface) those
  computed here from the written mesh and the contour file (to 1e-9), the
  same on two ranks (to 1e-6);
- no examination, a missing folder or NIfTI file, a folder without DICOM, a
  corrupt .dcm file, a series of one phase and, for a tracking to contour
  points, phases without their contour file: exit code 2, a message naming
  the file or folder, no result;
  image forces that turn elements inside out: exit code 1, no result.

The examination is read from DATA_FOLDER/cine-patient1 (CMake's
HEART_TEST_DATA); the part that needs it says so and is skipped where it is
absent.

usage: fit_cli.py HEART DATA_FOLDER inputs|examination (the bad inputs that
need no examination, or everything else; exit code 77, CTest's skip, without
the examination)"""
import glob
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile

import h5py
import numpy as np

from check_tally import check, report
from csv_rows import csv_rows

SIZE = ["--set", "mesh.size_mm=8"]  # for the bad inputs
MPI = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2"]


def run(*args):
    return subprocess.run([HEART, *args], capture_output=True, text=True)


def expect_error(work, name, message_part, *args, code=2):
    out = f"{work}/{name}"
    result = run("fit", *SIZE, *args, "--out", out)
    check(result.returncode == code, f"{name}: exit code {result.returncode}, expected {code}")
    check(message_part in result.stderr, f"{name}: message {result.stderr!r} lacks {message_part!r}")
    check(not os.path.exists(f"{out}/summary.json"), f"{name}: left a summary.json")


def write_nifti_cine(path, frame_s):
    """A NIfTI-1 cine of 3 phases of one 8 x 8 slice of 1.5 mm pixels, 8 mm
    thick, the phases `frame_s` apart (units mm and s)."""
    header = bytearray(348)
    struct.pack_into("<i", header, 0, 348)
    struct.pack_into("<8h", header, 40, 4, 8, 8, 1, 3, 1, 1, 1)
    struct.pack_into("<2h", header, 70, 16, 32)  # float32
    struct.pack_into("<8f", header, 76, 1, 1.5, 1.5, 8, frame_s, 1, 1, 1)
    struct.pack_into("<f", header, 108, 352)  # vox_offset
    header[123] = 2 | 8  # mm, s
    struct.pack_into("<2h", header, 252, 0, 1)  # sform
    struct.pack_into("<12f", header, 280, 1.5, 0, 0, 0, 0, 1.5, 0, 0, 0, 0, 8, 0)
    header[344:348] = b"n+1\0"
    with open(path, "wb") as f:
        f.write(header + bytes(4) + struct.pack("<192f", *range(192)))


def bad_inputs(work):
    expect_error(work, "missing", "does not exist", "--dicom", f"{work}/nowhere")
    expect_error(work, "no_examination", "--dicom DIR or --nifti FILE")
    expect_error(work, "nifti_missing", "none.nii.gz' does not exist", "--nifti",
                 f"{work}/none.nii.gz")
    os.makedirs(f"{work}/empty")
    with open(f"{work}/empty/notes.txt", "w") as f:
        f.write("not an image\n")
    expect_error(work, "no_dicom", f"no DICOM image under '{work}/empty'", "--dicom",
                       f"{work}/empty")
    os.makedirs(f"{work}/corrupt")
    with open(f"{work}/corrupt/broken.dcm", "wb") as f:
        f.write(b"\0" * 128 + b"DICM" + os.urandom(300))
    expect_error(work, "corrupt", "broken.dcm", "--dicom", f"{work}/corrupt")
    # A 4D NIfTI whose phases are no time apart is no cine.
    write_nifti_cine(f"{work}/timeless.nii", frame_s=0.0)
    expect_error(work, "nifti_timeless", "timeless.nii': its phases are 1 s apart", "--nifti",
                 f"{work}/timeless.nii")
    expect_error(work, "guide_points_unnamed", "give their folder with --reference", "--dicom",
                 f"{work}/empty", "--set", 'fit.forces="guide-points"')


def bad_inputs_of_the_examination(work, dicom, contours):
    os.makedirs(f"{work}/one_phase")
    shutil.copy(sorted(glob.glob(f"{dicom}/Se1/*.dcm"))[0], f"{work}/one_phase/")
    expect_error(work, "one_phase", "one phase only", "--dicom", f"{work}/one_phase")
    # Tracked to contour points, a phase without its file is known before
    # the fit.
    os.makedirs(f"{work}/few_contours")
    for frame in (0, 9):
        shutil.copy(f"{contours}/GPFile_{frame:03d}.txt", f"{work}/few_contours/")
    expect_error(work, "contours_missing", "lacks GPFile_001.txt, GPFile_002.txt", "--dicom",
                 dicom, "--reference", f"{work}/few_contours", "--set",
                 'fit.forces="guide-points"')
    # Image forces far too strong for the model: a computation that fails.
    expect_error(work, "inverted", "elements inside out", "--dicom", dicom, "--set",
                 "fit.edge_force_kpa_per_mm=1", code=1)
    # An affine refinement gone astray (steps of 40 mm, from the generic
    # RV: a determinant of 0.66) is not applied: the placement stays, with a
    # warning.
    out = f"{work}/affine_astray"
    result = run("fit", *SIZE, "--dicom", dicom, "--set", "fit.iterations=0", "--set",
                 "fit.track_iterations=0", "--set", "fit.affine_iterations=100", "--set",
                 "fit.affine_step_mm=40", "--set", "fit.rv_width_from_pools=false",
                 "--out", out)
    check(result.returncode == 0, f"affine_astray failed: {result.stderr}")
    if result.returncode == 0:
        with open(f"{out}/summary.json") as f:
            affine = json.load(f)["transform"]["affine_refinement"]
        check(not affine["applied"] and "determinant" in affine.get("warning", "")
              and "not applied" in result.stdout + result.stderr, f"affine_astray: {affine}")


def dicom_number(file, group, element):
    """A number of an explicit-VR little-endian DICOM header (the
    examination's encoding), read without a DICOM library."""
    with open(file, "rb") as f:
        data = f.read()
    at = data.find(struct.pack("<HH", group, element))
    length = struct.unpack("<H", data[at + 6:at + 8])[0]
    return float(data[at + 8:at + 8 + length].decode().strip("\0 "))


def cine_timing(dicom):
    """The slices' mean R-R interval (NominalInterval) and mean phase times
    from the first (TriggerTime), from every file's header."""
    cycles, phases = [], []
    for series in sorted(glob.glob(f"{dicom}/*/")):
        files = glob.glob(f"{series}*.dcm")
        cycles.append(dicom_number(files[0], 0x0018, 0x1062))
        t = sorted(dicom_number(f, 0x0018, 0x1060) for f in files)
        phases.append([x - t[0] for x in t])
    return (sum(cycles) / len(cycles),
            [sum(p[k] for p in phases) / len(phases) for k in range(len(phases[0]))])


def mean_displacement(observations):
    """The largest, over the times, of the mean displacement (mm) of the
    observed points."""
    by_time = {}
    for t, *v in csv_rows(observations):
        by_time.setdefault(t, []).append(v[3:])
    return max(sum(sum(u[c] for u in us) ** 2 for c in range(3)) ** 0.5 / len(us)
               for us in by_time.values())


def contour_rows(contour_file):
    """The rows of an analyst's contour file (GPFile_NNN.txt) after its
    header, each split into its fields (x y z, contour type, slice id, ...)."""
    with open(contour_file) as f:
        next(f)
        return [line.split() for line in f if line.strip()]


def mitral_heights(contours, axis):
    """Per phase, the mean height on `axis` (mm) of the analyst's mitral valve
    points, from GPFile_PHASE.txt (whose last column is not always the phase
    on the valve's rows)."""
    heights = {}
    for file in glob.glob(f"{contours}/GPFile_*.txt"):
        phase = int(os.path.basename(file)[len("GPFile_"):-len(".txt")])
        h = [float(x) * axis[0] + float(y) * axis[1] + float(z) * axis[2]
             for x, y, z, kind, *_ in contour_rows(file) if kind == "MITRAL_VALVE"]
        if h:
            heights[phase] = sum(h) / len(h)
    return dict(sorted(heights.items()))


def analyst_disc_volumes(contours):
    """Per phase, the analyst's LV and RV cavity volumes (ml) by disc
    summation: the area each short-axis slice's contour encloses (the RV's
    free wall and septum joined) times the slices' spacing, summed over the
    slices that have a contour at that phase. A contour is the file's points
    in order, in runs where they jump by more than 10 mm, the runs joined end
    to nearest end."""
    planes = {}
    with open(f"{contours}/SliceInfoFile.txt") as f:
        for line in f:
            w = line.split()
            origin, row, column = ([float(v) for v in w[k:k + 3]] for k in (4, 8, 11))
            planes[int(w[2])] = origin, row, column
    cross = lambda a, b: [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    dot = lambda a, b: sum(x * y for x, y in zip(a, b))
    normal = cross(*planes[1][1:])
    stack = [k for k, (_, r, c) in planes.items() if abs(dot(cross(r, c), normal)) > 0.99]
    heights = sorted(dot(planes[k][0], normal) for k in stack)
    spacing = (heights[-1] - heights[0]) / (len(heights) - 1)

    def area(points, origin, row, column):
        offsets = ([p - o for p, o in zip(x, origin)] for x in points)
        q = [(dot(d, row), dot(d, column)) for d in offsets]
        runs, run = [], [q[0]]
        for a, b in zip(q, q[1:]):
            if (a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2 > 100:
                runs.append(run)
                run = []
            run.append(b)
        runs.append(run)
        polygon = runs.pop(0)
        while runs:
            gap = lambda r, end: (r[end][0] - polygon[-1][0]) ** 2 + (r[end][1] - polygon[-1][1]) ** 2
            k, end = min(((k, end) for k in range(len(runs)) for end in (0, -1)),
                         key=lambda ke: gap(runs[ke[0]], ke[1]))
            nearest = runs.pop(k)
            polygon += nearest if end == 0 else nearest[::-1]
        return 0.5 * abs(sum(a[0] * b[1] - b[0] * a[1] for a, b in zip(polygon, polygon[1:] + polygon[:1])))

    kinds = {"lv": ("SAX_LV_ENDOCARDIAL",), "rv": ("SAX_RV_FREEWALL", "SAX_RV_SEPTUM")}
    volumes = {"lv": [], "rv": []}
    for phase in range(len(glob.glob(f"{contours}/GPFile_*.txt"))):
        rows = contour_rows(f"{contours}/GPFile_{phase:03d}.txt")
        for cavity, names in kinds.items():
            total = 0
            for k in stack:
                points = [[float(v) for v in r[:3]] for name in names for r in rows
                          if r[3] == name and int(r[4]) == k]
                if len(points) > 2:
                    total += area(points, *planes[k])
            volumes[cavity].append(total * spacing / 1000)
    return volumes


def fit(work, name, dicom, contours, *settings, launcher=()):
    out = f"{work}/{name}"
    result = subprocess.run([*launcher, HEART, "fit", "--dicom", dicom, "--reference",
                             contours, *settings, "--out", out], capture_output=True, text=True)
    check(result.returncode == 0, f"{name} failed: {result.stderr}")
    if result.returncode:
        return None
    with open(f"{out}/summary.json") as f:
        return json.load(f)


def stiffened_tracking(work, dicom, contours):
    """A tracking far softer than the default (0.4 kPa) folds the wall at
    many phases (10 of 24): each is fitted again from the one before,
    stiffer, and the tracking goes on."""
    summary = fit(work, "soft_tracking", dicom, contours, "--set", "fit.track_stiffness_kpa=0.4")
    if summary is None:
        return
    stiffening = summary["tracking_stiffening"]
    check(len(stiffening) == 25 and stiffening[0] == 1 and max(stiffening) >= 2
          and all(s in (1, 2, 4, 8) for s in stiffening), f"tracking stiffening {stiffening}")


def tetrahedra_quality(h5_file):
    """Q = 2 sqrt(6) r_in / l_max (1 for the regular tetrahedron) of every cell
    of a mesh as heart writes it, computed here from its nodes."""
    with h5py.File(h5_file) as f:
        t = f["/Mesh/mesh/geometry"][:][f["/Mesh/mesh/topology"][:]]  # cells x 4 x 3
    volume = np.abs(np.einsum("ij,ij->i", t[:, 1] - t[:, 0],
                              np.cross(t[:, 2] - t[:, 0], t[:, 3] - t[:, 0]))) / 6
    area = sum(0.5 * np.linalg.norm(np.cross(t[:, b] - t[:, a], t[:, c] - t[:, a]), axis=1)
               for a, b, c in ((0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3)))
    longest = np.max([np.linalg.norm(t[:, i] - t[:, j], axis=1)
                      for i in range(4) for j in range(i + 1, 4)], axis=0)
    return 2 * np.sqrt(6) * (3 * volume / area) / longest


# The surface each contour type of the analyst's files (after its SAX_ or
# LAX_) is scored against: the RV endocardium is drawn as free wall and septum.
SURFACE_OF_CONTOUR = {"LV_ENDOCARDIAL": "lv_endocardium", "LV_EPICARDIAL": "lv_epicardium",
                      "RV_FREEWALL": "rv_endocardium", "RV_SEPTUM": "rv_endocardium",
                      "RV_EPICARDIAL": "rv_epicardium"}


def scored_surfaces(h5_file):
    """The triangles (mm) of each surface the fit is scored on, from a mesh as
    heart writes it: the facets' tags (1 LV endocardium, 2 RV endocardium, 3
    epicardium), the RV epicardium the epicardium of the RV free wall's cells
    (segment 18), and the septum's RV side part of the LV epicardium."""
    with h5py.File(h5_file) as f:
        x = f["/Mesh/mesh/geometry"][:] * 1e3
        facets = f["/MeshTags/boundary/topology"][:]
        tags = f["/MeshTags/boundary/Values"][:].ravel()
        cells = f["/MeshTags/segment/topology"][:]
        segments = f["/MeshTags/segment/Values"][:].ravel()
    segment_of_face = {}
    for cell, segment in zip(cells, segments):
        for left_out in range(4):
            segment_of_face[frozenset(np.delete(cell, left_out))] = segment
    on_rv = np.array([segment_of_face[frozenset(f)] == 18 for f in facets])
    chosen = {"lv_endocardium": tags == 1, "rv_endocardium": tags == 2,
              "rv_epicardium": (tags == 3) & on_rv,
              "lv_epicardium": ((tags == 3) & ~on_rv) | ((tags == 2) & ~on_rv)}
    return {s: x[facets[c]] for s, c in chosen.items()}


def distances_to(points, triangles):
    """Each point's distance to the nearest triangle: to its plane where the
    point's projection falls inside it, else to its nearest edge."""
    a, b, c = triangles[:, 0], triangles[:, 1], triangles[:, 2]
    normal = np.cross(b - a, c - a)
    normal /= np.linalg.norm(normal, axis=1)[:, None]
    out = []
    for p in points:
        height = np.einsum("ij,ij->i", p - a, normal)
        q = p - height[:, None] * normal
        inside = np.ones(len(a), dtype=bool)
        for u, v in ((a, b), (b, c), (c, a)):
            inside &= np.einsum("ij,ij->i", np.cross(v - u, q - u), normal) >= 0
        edges = []
        for u, v in ((a, b), (b, c), (c, a)):
            t = np.clip(np.einsum("ij,ij->i", p - u, v - u) / np.einsum("ij,ij->i", v - u, v - u),
                        0, 1)
            edges.append(np.linalg.norm(p - (u + t[:, None] * (v - u)), axis=1))
        out.append(np.min(np.where(inside, np.abs(height), np.min(edges, axis=0))))
    return np.array(out)


def reference_points(contour_file):
    """The analyst's points (x, y, z) in a contour file, by the surface they
    are scored against."""
    points = {}
    for x, y, z, kind, *_ in contour_rows(contour_file):
        if surface := SURFACE_OF_CONTOUR.get(kind.partition("_")[2]):
            points.setdefault(surface, []).append([float(x), float(y), float(z)])
    return {s: np.array(p) for s, p in points.items()}


def patient_fit(work, dicom, contours):
    summary = fit(work, "fit", dicom, contours)
    if summary is None:
        return
    out = f"{work}/fit"
    q = summary["quality"]["after"]
    check(q["mean"] >= 0.65 and q["min"] >= 0.1, f"fitted mesh quality {q}")
    # The written mesh, the beat's unloaded reference, is the fitted one moved:
    # its quality as reported, and no cell degenerate.
    written, reported = tetrahedra_quality(f"{out}/mesh.h5"), summary["unloading"]["quality"]
    check(abs(written.mean() - reported["mean"]) < 1e-9 and abs(written.min() - reported["min"]) < 1e-9
          and written.min() >= 0.1,
          f"the written mesh's quality {written.mean():.4f} mean, {written.min():.4f} min; "
          f"reported {reported}")
    placed, fitted = summary["placement_distance_mm"], summary["distance_mm"]
    lv, lv_epi = fitted["lv_endocardium"], fitted["lv_epicardium"]
    # The targets for the LV at end-diastole: 1.5 mm (endocardium)
    # and 2.5 mm (epicardium, the LV wall's outer boundary).
    check(lv["points"] > 300 and lv["mean"] <= 1.5, f"LV endocardium {lv}")
    check(lv_epi["points"] > 300 and lv_epi["mean"] <= 2.5, f"LV epicardium {lv_epi}")
    # At the analyst's end-systole (the smallest LV contours: phase 9 to 10),
    # the tracked surfaces: the LV within the same 1.5 and 2.5 mm.
    es = summary["distance_mm_es"]
    check(es["phase"] in (9, 10) and es["lv_endocardium"]["mean"] <= 1.5
          and es["lv_epicardium"]["mean"] <= 2.5, f"end-systole: {es}")
    # The distances by slice: the slices of the analyst's contours of each
    # surface, whose points make the whole's.
    rows = contour_rows(f"{contours}/GPFile_000.txt")
    for surface, d in fitted.items():
        ids = {r[4] for r in rows
               if r[3][:4] in ("SAX_", "LAX_") and SURFACE_OF_CONTOUR.get(r[3][4:]) == surface}
        points = sum(s["points"] for s in d["per_slice"].values())
        check(set(d["per_slice"]) == ids and points == d["points"],
              f"{surface}: per slice {d['per_slice']} against slices {sorted(ids)}, "
              f"{d['points']} points")
    # The deformable model brings every surface closer to the analyst's contours.
    for surface in ("lv_endocardium", "lv_epicardium", "rv_endocardium", "rv_epicardium"):
        check(fitted[surface]["mean"] < placed[surface]["mean"],
              f"{surface}: {fitted[surface]['mean']:.2f} mm after the deformable model, "
              f"{placed[surface]['mean']:.2f} after the placement")
    for phase in ("ed", "es"):
        overlays = glob.glob(f"{out}/overlay_*_{phase}.png")
        check(len(overlays) == 11, f"{len(overlays)} overlays at {phase} for 11 slices")
    labels = glob.glob(f"{out}/pools/*.nii.gz")
    check(len(labels) == 11, f"{len(labels)} label images for 11 slices")

    # Tracking: 25 phases; observations of the 24 after the first (their
    # origin), on the beat's time grid.
    volumes = summary["volumes_ml"]
    check(len(volumes["lv_cavity"]) == 25, f"{len(volumes['lv_cavity'])} tracked phases")
    rows = csv_rows(f"{out}/observations.csv")
    times = sorted({r[0] for r in rows})
    per_phase = sum(1 for r in rows if r[0] == times[0])
    check(len(times) == 24 and len(rows) == 24 * per_phase and per_phase > 1000,
          f"{len(rows)} observation rows at {len(times)} times, {per_phase} at the first")
    cycle, phase_ms = cine_timing(dicom)
    beat = summary["beat"]
    dt = beat["dt_ms"]
    check(abs(beat["cycle_ms"] - cycle) <= 1e-9 * cycle, f"cycle {beat['cycle_ms']} ms, headers {cycle}")
    check(0 < dt <= 5 and abs(beat["period_ms"] - cycle) <= dt / 2,
          f"time step {dt} ms, period {beat['period_ms']} ms for a cycle of {cycle}")
    for t, expected in zip(times, phase_ms[1:]):
        check(abs(t - expected) <= 1e-3 * dt and abs(t / dt - round(t / dt)) <= 1e-9,
              f"observation time {t} ms: the phase's is {expected}, the time step {dt}")
    changes = csv_rows(f"{out}/volumes.csv")
    lv = volumes["lv_cavity"]
    check(len(changes) == 24 and all(abs(c[1] - (v - lv[0])) <= 1e-9 * lv[0]
                                     for c, v in zip(changes, lv[1:])),
          "volumes.csv is not the LV volume's change from the first phase at the 24 others")
    # The cavities by disc summation, the rule cardiac MRI reports by, against
    # the analyst's contours' by the same rule: the LV's end-diastolic volume
    # within what the 1.5 mm asked of its endocardium makes of a section of
    # the placed radius r (2 x 1.5 / r of its area), and its ejection
    # fraction within 5 points (the coefficient of repeatability of the LV EF
    # between two observers of one scan is 2.8 to 10 points, Gandy et al.,
    # J Magn Reson Imaging 2008).
    analyst = analyst_disc_volumes(contours)["lv"]
    discs = summary["disc_volumes_ml"]["lv_cavity"]
    bound = 2 * 1.5 / summary["transform"]["lv_cavity_radius_mm"]
    check(len(discs) == 25 and abs(discs[0] / analyst[0] - 1) <= bound,
          f"LV EDV by disc summation {discs[0]:.1f} ml, the analyst's contours' "
          f"{analyst[0]:.1f} ml (within {100 * bound:.1f} % asked)")
    expected = 100 * (max(analyst) - min(analyst)) / max(analyst)
    ef = summary["ef_percent_discs"]["lv"]
    check(abs(ef - expected) <= 5,
          f"LV EF by disc summation {ef:.1f} %, the analyst's contours' {expected:.1f} %")
    # The base follows the valve planes: its descent towards the apex from
    # end-diastole against that of the analyst's mitral valve points (their
    # mean on the long axis), at every phase that has them; the edges alone
    # leave the base where it was (6.7 mm RMS off, 1.8 of the analyst's
    # 12.6 mm at end-systole).
    axis = summary["transform"]["long_axis"]
    mitral = mitral_heights(contours, axis)
    descent = summary["base_descent_mm"]
    misses = [descent[p] - (mitral[0] - h) for p, h in mitral.items()]
    rms = (sum(m * m for m in misses) / len(misses)) ** 0.5
    check(len(misses) == 25 and rms < 3.0,
          f"base descent {rms:.2f} mm RMS from the analyst's mitral points' at {len(misses)} phases")
    with open(f"{out}/patient.toml") as f:
        patient = f.read()
    for line in (f"dt_ms = {dt!r}", 'origin = "end-diastole"', 'components = "normal"',
                 'base = "robin"'):
        check(f"\n{line}\n" in patient, f"patient.toml lacks {line!r}")

    # The same fit on two ranks, observing the LV only: the same figures, and
    # fewer observed points, every one of them among all the surfaces'.
    parallel = fit(work, "fit_np2", dicom, contours, "--set", 'fit.observed_surfaces="lv"',
                   launcher=MPI)
    if parallel is not None:
        every_point = {tuple(round(c, 3) for c in r[1:4]) for r in rows if r[0] == times[0]}
        lv_points = [tuple(round(c, 3) for c in r[1:4])
                     for r in csv_rows(f"{work}/fit_np2/observations.csv") if r[0] == times[0]]
        check(0.3 * per_phase < len(lv_points) < 0.8 * per_phase
              and all(p in every_point for p in lv_points),
              f"{len(lv_points)} LV points of {per_phase}, or not among them")
        for surface, d in fitted.items():
            p = parallel["distance_mm"][surface]["mean"]
            check(abs(p - d["mean"]) <= 1e-6 * d["mean"], f"{surface}: {d['mean']} serially, {p} on 2 ranks")
        a, b = summary["ef_percent"]["lv"], parallel["ef_percent"]["lv"]
        check(abs(a - b) <= 1e-6 * a, f"LV EF {a} serially, {b} on 2 ranks")

    # A beat on the fitted mesh with patient.toml (its base not normal to z).
    patient = ["--config", f"{out}/patient.toml", "--mesh", f"{out}/mesh.xdmf"]
    beat = run("simulate", *patient, "--out", f"{work}/beat")
    check(beat.returncode == 0, f"a beat on the fitted mesh failed: {beat.stderr}")
    if beat.returncode == 0:
        with open(f"{work}/beat/summary.json") as f:
            beat_summary = json.load(f)
        lv_beat, preloaded = beat_summary["lv"], beat_summary["preload_volumes_ml"]
        check(lv_beat["ef_percent"] > 20, f"beat on the fitted mesh: EF {lv_beat['ef_percent']} %")
        # The mesh is the unloaded heart: preloaded, it is the fitted one.
        for c in ("lv", "rv"):
            fitted_ml = volumes[f"{c}_cavity"][0]
            check(abs(preloaded[c] / fitted_ml - 1) < 5e-3,
                  f"{c}: {preloaded[c]:.2f} ml preloaded, {fitted_ml:.2f} fitted")
    held = run("observe", *patient, "--set", "observation.surfaces=true", "--set",
               "estimation.groups=[]", "--out", f"{work}/beat_nodes")
    check(held.returncode == 0, f"observing the beat on the fitted mesh failed: {held.stderr}")
    if held.returncode == 0:
        drift = mean_displacement(f"{work}/beat_nodes/observations.csv")
        check(drift < 10, f"the surface nodes move by {drift:.2f} mm on average")

    # The examination's own observations estimated: one sigma_0 for the LV,
    # stopped after one iteration (a step under 100 %).
    estimate = run("estimate", *patient, "--observations", f"{out}/observations.csv", "--set",
                   "estimation.groups=[[1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17]]",
                   "--set", "estimation.tolerance=1", "--out", f"{work}/estimate")
    check(estimate.returncode == 0, f"the estimation on the examination failed: {estimate.stderr}")
    if estimate.returncode == 0:
        with open(f"{work}/estimate/estimate.json") as f:
            costs = [it["cost"] for it in json.load(f)["iterations"]]
        # What the model cannot explain (the tracking's errors) dominates the
        # misfit: the step lowers it by a few percent.
        check(len(costs) >= 2 and costs[-1] < costs[0], f"costs {costs}")


def guide_point_fit(work, dicom, contours):
    """The model pulled to the analyst's end-diastolic points instead of the
    images' edges: the points' mean distance as the fit measures it while
    pulling is the one the summary scores (by another search), it falls
    from the placement's several millimetres to about a millimetre, the
    summary's scores are those computed here from the written mesh, and two
    ranks give the serial figures."""
    settings = ("--set", 'fit.forces="guide-points"', "--set", "fit.iterations=150", "--set",
                "fit.track_iterations=0", "--set", "fit.unload_iterations=0")
    serial = fit(work, "guided", dicom, contours, *settings)
    parallel = fit(work, "guided_np2", dicom, contours, *settings, launcher=MPI)
    if serial is None or parallel is None:
        return
    before, after = serial["deformable"]["guide_point_distance_mm"]
    scored = serial["distance_mm"]
    points = sum(d["points"] for d in scored.values())
    mean = sum(d["points"] * d["mean"] for d in scored.values()) / points
    check(abs(after - mean) <= 1e-9 * mean, f"guide points {after} mm from the surfaces as pulled, "
          f"{mean} as scored")
    check(before > 4 and after < 1.25, f"guide points {before} mm from the placed surfaces, {after} fitted")
    # The scores computed here, from the written mesh (the fitted one, with
    # no unloading) and the end-diastolic contour file (no breath-hold shift
    # in a guide-point fit).
    triangles = scored_surfaces(f"{work}/guided/mesh.h5")
    points = reference_points(f"{contours}/GPFile_000.txt")
    for surface, d in scored.items():
        here = distances_to(points[surface], triangles[surface])
        for figure, value in (("mean", here.mean()), ("median", np.median(here)),
                              ("p95", np.percentile(here, 95))):
            check(len(here) == d["points"] and abs(value - d[figure]) <= 1e-9 * value,
                  f"{surface}: {figure} {d[figure]} mm of {d['points']} points scored, "
                  f"{value} of {len(here)} here")
    for surface, d in scored.items():
        p = parallel["distance_mm"][surface]["mean"]
        check(abs(p - d["mean"]) <= 1e-6 * d["mean"], f"guided {surface}: {d['mean']} serially, {p} on 2 ranks")


def main(work, part):
    if part == "inputs":
        bad_inputs(work)
        return report()
    patient = os.path.join(DATA, "cine-patient1")
    dicom = os.path.join(patient, "dicoms", "patient1")
    contours = os.path.join(patient, "guidepoints", "default", "patient1")
    if not os.path.isdir(dicom):
        print(f"SKIP: no examination at {dicom}")
        return 77  # CTest's SKIP_RETURN_CODE
    bad_inputs_of_the_examination(work, dicom, contours)
    patient_fit(work, dicom, contours)
    stiffened_tracking(work, dicom, contours)
    guide_point_fit(work, dicom, contours)
    return report()


if __name__ == "__main__":
    HEART, DATA, PART = sys.argv[1], sys.argv[2], sys.argv[3]
    with tempfile.TemporaryDirectory() as work:
        sys.exit(main(work, PART))
