"""Opens each view listed in EXPECTED.json with ParaView's own reader and
checks, frame by frame: one dataset (not a collection of blocks), the
expected point and cell counts and arrays, and the same values, points and
cells as the separate grids of the XDMF file it is a view of (read by the
same reader). Then renders the last frame (warped by the displacement where
there is one) coloured by an array, and checks the picture: a PNG with more
than the background's colour and one other.

usage: pvbatch paraview_check.py EXPECTED.json (written by paraview_views.py)"""
import json
import sys

import numpy as np
from paraview import servermanager
from paraview.simple import (ColorBy, CreateView, Delete, OpenDataFile, ResetCamera, SaveScreenshot,
                             Show, WarpByVector)
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

from check_tally import check, report


def times(reader):
    """The reader's frames; None stands for the one frame of a file without time."""
    t = reader.TimestepValues
    return ([t] if isinstance(t, float) else list(t)) or [None]


def fetch(reader, t):
    reader.UpdatePipeline() if t is None else reader.UpdatePipeline(t)
    return servermanager.Fetch(reader)


def datasets(data):
    """The datasets of a (possibly nested) collection, or the dataset itself."""
    if data.IsA("vtkMultiBlockDataSet"):
        return [d for i in range(data.GetNumberOfBlocks()) for d in datasets(data.GetBlock(i))]
    if data.IsA("vtkMultiPieceDataSet"):
        return [d for i in range(data.GetNumberOfPieces()) for d in datasets(data.GetPiece(i))]
    return [data] if data is not None else []


def numbers(vtk_array):
    """A copy: a view of a VTK array dies with the dataset that holds it."""
    return np.array(vtk_to_numpy(vtk_array))


def arrays(attributes):
    return {attributes.GetArrayName(i): numbers(attributes.GetArray(i))
            for i in range(attributes.GetNumberOfArrays())}


def geometry(d):
    return numbers(d.GetPoints().GetData()), numbers(d.GetCells().GetConnectivityArray())


def grids(data):
    """Each array of the datasets in data, with the points and cells of its dataset."""
    found = {}
    for d in datasets(data):
        for centre, attributes in (("point", d.GetPointData()), ("cell", d.GetCellData())):
            for name, values in arrays(attributes).items():
                found[(centre, name)] = (values, *geometry(d))
    return found


class Source:
    """The separate grids of the original file: the tags (its grids without a
    time, which the reader leaves out when asked for a time), the fields
    written once (at its first time) and those of a frame."""

    def __init__(self, path):
        untimed = OpenDataFile(path)
        self.fixed = grids(fetch(untimed, None))
        self.reader = OpenDataFile(path)
        self.fixed.update(grids(fetch(self.reader, times(self.reader)[0])))

    def at(self, t):
        found = dict(self.fixed)
        if t is not None:
            found.update(grids(fetch(self.reader, t)))
        return found


def check_frame(view, e, source, t):
    where = f"{e['file']} at t = {t}"
    data = fetch(view, t)
    check(data.IsA("vtkUnstructuredGrid"), f"{where}: a {data.GetClassName()}, not one dataset")
    if not data.IsA("vtkUnstructuredGrid"):
        return
    check(data.GetNumberOfPoints() == e["points"],
          f"{where}: {data.GetNumberOfPoints()} points for {e['points']} nodes")
    if e["cells"] is not None:
        check(data.GetNumberOfCells() == e["cells"],
              f"{where}: {data.GetNumberOfCells()} cells for {e['cells']}")
    point, cell = arrays(data.GetPointData()), arrays(data.GetCellData())
    check(sorted(point) == sorted(e["point_arrays"]), f"{where}: point arrays {sorted(point)}")
    check(sorted(cell) == sorted(e["cell_arrays"]), f"{where}: cell arrays {sorted(cell)}")
    original = source.at(t)
    points, cells = geometry(data)
    for centre, values in (("point", point), ("cell", cell)):
        for name, v in values.items():
            if (centre, name) not in original:
                check(False, f"{where}: no grid of {e['source']} has the {centre} array {name}")
                continue
            w, w_points, w_cells = original[(centre, name)]
            check(np.array_equal(v, w), f"{where}: {name} differs from {e['source']}")
            # The same cells, in the same order, for the values to belong to them.
            check(np.array_equal(points, w_points) and np.array_equal(cells, w_cells),
                  f"{where}: the grid of {name} in {e['source']} has other points or cells")


def check_picture(view, e):
    render = CreateView("RenderView")
    render.ViewSize = [480, 360]
    shown = view
    if "displacement" in e["point_arrays"]:
        shown = WarpByVector(Input=view, Vectors=["POINTS", "displacement"])
    display = Show(shown, render)
    ColorBy(display, ("CELLS", e["colour"]))
    display.RescaleTransferFunctionToDataRange(True)
    ResetCamera(render)
    SaveScreenshot(e["picture"], render, ImageResolution=[480, 360])
    Delete(render)
    png = vtkPNGReader()
    png.SetFileName(e["picture"])
    png.Update()
    image = png.GetOutput()
    check(image.GetNumberOfPoints() == 480 * 360, f"{e['picture']}: not a 480 x 360 picture")
    if image.GetNumberOfPoints():
        pixels = vtk_to_numpy(image.GetPointData().GetScalars())
        colours = len(np.unique(pixels.reshape(len(pixels), -1), axis=0))
        check(colours > 2, f"{e['picture']}: {colours} colours")


def main(expected):
    for e in expected:
        view, source = OpenDataFile(e["file"]), Source(e["source"])
        frames = times(view)
        check(len(frames) == e["frames"], f"{e['file']}: {len(frames)} frames for {e['frames']}")
        for t in frames:
            check_frame(view, e, source, t)
        view.UpdatePipeline() if frames[-1] is None else view.UpdatePipeline(frames[-1])
        check_picture(view, e)
    return report()


if __name__ == "__main__":
    with open(sys.argv[1]) as f:
        sys.exit(main(json.load(f)))
