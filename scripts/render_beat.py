"""Renders a beat of `heart simulate` with ParaView at end-diastole (the frame
of largest LV volume) and end-systole (of smallest), warped by the
displacement and coloured by the fibre stress on one scale, from the side
with the base up.

usage: xvfb-run -a pvbatch scripts/render_beat.py BEAT_DIR OUTPUT_PREFIX
writes OUTPUT_PREFIX_end_diastole.png and OUTPUT_PREFIX_end_systole.png"""
import csv
import sys

from paraview.simple import (Calculator, ColorBy, CreateView, Delete, GetColorTransferFunction,
                             GetScalarBar, OpenDataFile, SaveScreenshot, Show, Text,
                             WarpByVector)
from paraview import servermanager

SIZE = [640, 520]
STRESS = "fibre_stress_kpa"


def lv_volumes(beat):
    """LV volume (ml) by time (s) from hemodynamics.csv."""
    with open(f"{beat}/hemodynamics.csv") as f:
        return {float(row["t_s"]): float(row["v_lv_ml"]) for row in csv.DictReader(f)}


def volume_at(volumes, t):
    return volumes[min(volumes, key=lambda s: abs(s - t))]


def peak_stress_kpa(reader, times):
    peak = 0
    for t in times:
        reader.UpdatePipeline(t)
        stress = servermanager.Fetch(reader).GetCellData().GetArray("fibre_stress")
        peak = max(peak, stress.GetRange()[1] / 1000)
    return peak


def render(reader, t, label, stress_range, png):
    view = CreateView("RenderView")
    view.ViewSize = SIZE
    view.ViewTime = t
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [1, 1, 1]
    warped = WarpByVector(Input=reader, Vectors=["POINTS", "displacement"])
    kpa = Calculator(Input=warped, AttributeType="Cell Data", ResultArrayName=STRESS,
                     Function="fibre_stress / 1000")
    display = Show(kpa, view)
    ColorBy(display, ("CELLS", STRESS))
    colours = GetColorTransferFunction(STRESS)
    colours.ApplyPreset("Inferno (matplotlib)", True)
    colours.RescaleTransferFunction(*stress_range)
    bar = GetScalarBar(colours, view)
    bar.Title = "fibre stress (kPa)"
    bar.RangeLabelFormat = "%.0f"
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0, 0, 0]
    display.SetScalarBarVisibility(view, True)
    title = Text(Text=label)
    title_display = Show(title, view)
    title_display.Color = [0, 0, 0]
    title_display.WindowLocation = "Upper Left Corner"
    title_display.FontSize = 14
    # The same camera for both frames: from the side of the LV free wall
    # (-y), base up (+z), the reference heart's centre in view.
    bounds = reader.GetDataInformation().GetBounds()
    centre = [(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2, (bounds[4] + bounds[5]) / 2]
    size = max(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4])
    view.CameraFocalPoint = centre
    view.CameraPosition = [centre[0] + 0.6 * size, centre[1] - 2.2 * size, centre[2] + 0.9 * size]
    view.CameraViewUp = [0, 0, 1]
    view.CameraParallelProjection = 1
    view.CameraParallelScale = 0.75 * size
    SaveScreenshot(png, view, ImageResolution=SIZE)
    Delete(view)


def main(beat, prefix):
    reader = OpenDataFile(f"{beat}/motion_paraview.xdmf")
    volumes = lv_volumes(beat)
    frames = list(reader.TimestepValues)
    by_volume = sorted(frames, key=lambda t: volume_at(volumes, t))
    end_systole, end_diastole = by_volume[0], by_volume[-1]
    stress_range = [0, peak_stress_kpa(reader, [end_diastole, end_systole])]
    reader.UpdatePipeline(frames[0])
    for name, t in (("end_diastole", end_diastole), ("end_systole", end_systole)):
        label = f"{name.replace('_', '-')}: t = {t * 1e3:.0f} ms, LV {volume_at(volumes, t):.0f} ml"
        render(reader, t, label, stress_range, f"{prefix}_{name}.png")
        print(f"{prefix}_{name}.png: {label}")


if __name__ == "__main__":
    main(*sys.argv[1:3])
