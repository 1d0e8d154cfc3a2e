"""heart fit on the shared cine examination, measured against its analyst's
contours, and its bad inputs.

- the placed heart: mesh quality mean >= 0.65 and min >= 0.1 (the issue's
  bound for a fitted mesh), its LV endocardium within 4 mm (mean) of the
  analyst's end-diastolic contour points, an overlay per slice, and a beat
  runs on the fitted mesh;
- a missing folder, a folder without DICOM, a corrupt .dcm file and a series
  of one phase: exit code 2, a message naming the file or folder, no result.

The examination is read from DATA_FOLDER/cine-patient1 (CMake's
HEART_TEST_DATA); the checks that need it are skipped, with a message, where it
is absent.

usage: fit_cli.py HEART DATA_FOLDER"""
import glob
import json
import os
import shutil
import subprocess
import sys
import tempfile

from check_tally import check, report

SIZE = ["--set", "mesh.size_mm=8"]


def run(*args):
    return subprocess.run([HEART, *args], capture_output=True, text=True)


def expect_input_error(work, name, message_part, *args):
    out = f"{work}/{name}"
    result = run("fit", *SIZE, *args, "--out", out)
    check(result.returncode == 2, f"{name}: exit code {result.returncode}, expected 2")
    check(message_part in result.stderr, f"{name}: message {result.stderr!r} lacks {message_part!r}")
    check(not os.path.exists(f"{out}/summary.json"), f"{name}: left a summary.json")


def bad_inputs(work, dicom):
    expect_input_error(work, "missing", "does not exist", "--dicom", f"{work}/nowhere")
    os.makedirs(f"{work}/empty")
    with open(f"{work}/empty/notes.txt", "w") as f:
        f.write("not an image\n")
    expect_input_error(work, "no_dicom", f"no DICOM image under '{work}/empty'", "--dicom",
                       f"{work}/empty")
    os.makedirs(f"{work}/corrupt")
    with open(f"{work}/corrupt/broken.dcm", "wb") as f:
        f.write(b"\0" * 128 + b"DICM" + os.urandom(300))
    expect_input_error(work, "corrupt", "broken.dcm", "--dicom", f"{work}/corrupt")
    if dicom:
        os.makedirs(f"{work}/one_phase")
        shutil.copy(sorted(glob.glob(f"{dicom}/Se1/*.dcm"))[0], f"{work}/one_phase/")
        expect_input_error(work, "one_phase", "one phase only", "--dicom", f"{work}/one_phase")


def patient_fit(work, dicom, contours):
    out = f"{work}/fit"
    result = run("fit", *SIZE, "--dicom", dicom, "--reference", contours, "--out", out)
    check(result.returncode == 0, f"fit failed: {result.stderr}")
    if result.returncode:
        return
    with open(f"{out}/summary.json") as f:
        summary = json.load(f)
    q = summary["quality"]["after"]
    check(q["mean"] >= 0.65 and q["min"] >= 0.1, f"fitted mesh quality {q}")
    lv = summary["distance_mm"]["lv_endocardium"]
    check(lv["points"] > 300 and lv["mean"] < 4.0, f"LV endocardium {lv}")
    overlays = glob.glob(f"{out}/overlay_*_ed.png")
    check(len(overlays) == 11, f"{len(overlays)} overlays for 11 slices")
    beat = subprocess.run([HEART, "simulate", "--mesh", f"{out}/mesh.xdmf", "--set",
                           "boundary.base=fixed", "--set", "time.period_ms=400", "--out",
                           f"{work}/beat"], capture_output=True, text=True)
    check(beat.returncode == 0, f"a beat on the fitted mesh failed: {beat.stderr}")
    if beat.returncode == 0:
        with open(f"{work}/beat/summary.json") as f:
            lv_beat = json.load(f)["lv"]
        check(lv_beat["ef_percent"] > 20, f"beat on the fitted mesh: EF {lv_beat['ef_percent']} %")


def main(work):
    patient = os.path.join(DATA, "cine-patient1")
    dicom = os.path.join(patient, "dicoms", "patient1")
    contours = os.path.join(patient, "guidepoints", "default", "patient1")
    have_data = os.path.isdir(dicom)
    bad_inputs(work, dicom if have_data else None)
    if have_data:
        patient_fit(work, dicom, contours)
    else:
        print(f"SKIP the patient fit: no examination at {dicom}")
    return report()


if __name__ == "__main__":
    HEART, DATA = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as work:
        sys.exit(main(work))
