#!/usr/bin/python3
"""Renders a heart mesh written by `heart mesh` (as the paper's fig. 1):
a short-axis slice and a 3D view, coloured by AHA segment and by fibre
elevation. usage: render_mesh.py DIR/mesh.h5 OUTPUT_DIR [z_mm]"""
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

EPICARDIUM, BASE = 3, 4


def read(path):
    with h5py.File(path, "r") as f:
        x = f["Mesh/mesh/geometry"][:] * 1e3  # mm
        cells = f["Mesh/mesh/topology"][:]
        f0 = f["Function/f0/0"][:]
        # Cell tags are listed by their vertices, in their own order.
        key = {tuple(sorted(c)): i for i, c in enumerate(cells)}
        segment = np.zeros(len(cells), dtype=int)
        for c, v in zip(f["MeshTags/segment/topology"][:], f["MeshTags/segment/Values"][:, 0]):
            segment[key[tuple(sorted(c))]] = v
        facets = f["MeshTags/boundary/topology"][:]
        facet_tag = f["MeshTags/boundary/Values"][:, 0]
    return x, cells, f0, segment, facets, facet_tag


def elevation_deg(f0, centroid):
    """Angle of the fibre against the short-axis plane, about the LV axis."""
    r = np.hypot(centroid[:, 0], centroid[:, 1])
    circ = (-centroid[:, 1] * f0[:, 0] + centroid[:, 0] * f0[:, 1]) / np.maximum(r, 1e-12)
    e = np.degrees(np.arctan2(f0[:, 2], circ))
    return np.where(e > 90, e - 180, np.where(e <= -90, e + 180, e))


def slice_polygons(x, cells, z):
    """Intersection of each tetrahedron with the plane z: (polygons, cell ids)."""
    polygons, ids = [], []
    edges = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]
    for i, c in enumerate(cells):
        p = x[c]
        s = p[:, 2] - z
        if s.min() >= 0 or s.max() <= 0:
            continue
        pts = [p[a] + (p[b] - p[a]) * s[a] / (s[a] - s[b]) for a, b in edges if s[a] * s[b] < 0]
        pts = np.array(pts)[:, :2]
        centre = pts.mean(axis=0)
        order = np.argsort(np.arctan2(pts[:, 1] - centre[1], pts[:, 0] - centre[0]))
        polygons.append(pts[order])
        ids.append(i)
    return polygons, np.array(ids)


def main():
    path, out = sys.argv[1], sys.argv[2]
    x, cells, f0, segment, facets, facet_tag = read(path)
    centroid = x[cells].mean(axis=1)
    elevation = elevation_deg(f0, centroid)
    lv = segment <= 17
    z = float(sys.argv[3]) if len(sys.argv) > 3 else np.median(centroid[lv & (segment >= 7) & (segment <= 12), 2])

    polygons, ids = slice_polygons(x, cells, z)
    fig, axes = plt.subplots(1, 2, figsize=(11, 5))
    for ax, values, cmap, label, limits in [
        (axes[0], segment[ids], "tab20", "AHA segment (18: RV free wall)", (0.5, 20.5)),
        (axes[1], elevation[ids], "jet", "fibre elevation (deg)", (-90, 90)),
    ]:
        pc = PolyCollection(polygons, array=values, cmap=cmap, edgecolors="face")
        pc.set_clim(*limits)
        ax.add_collection(pc)
        ax.autoscale()
        ax.set_aspect("equal")
        ax.set_xlabel("x (mm), septum towards +x")
        ax.set_ylabel("y (mm), anterior towards +y")
        fig.colorbar(pc, ax=ax, label=label)
    fig.suptitle(f"short-axis slice z = {z:.1f} mm")
    fig.tight_layout()
    fig.savefig(f"{out}/short_axis.png", dpi=120)

    # 3D: outer surface coloured by the segment of the cell behind each facet.
    owner = {}
    for i, c in enumerate(cells):
        for face in ((0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3)):
            owner[tuple(sorted(c[list(face)]))] = i
    outer = facets[(facet_tag == EPICARDIUM) | (facet_tag == BASE)]
    facet_cell = np.array([owner[tuple(sorted(f))] for f in outer])
    fig = plt.figure(figsize=(11, 5.5))
    for k, (values, cmap, label, limits) in enumerate([
        (segment[facet_cell], "tab20", "AHA segment", (0.5, 20.5)),
        (elevation[facet_cell], "jet", "fibre elevation (deg)", (-90, 90)),
    ]):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        pc = Poly3DCollection(x[outer], array=values, cmap=cmap, edgecolors="none")
        pc.set_clim(*limits)
        ax.add_collection3d(pc)
        lo, hi = x.min(axis=0), x.max(axis=0)
        ax.set_xlim(lo[0], hi[0]), ax.set_ylim(lo[1], hi[1]), ax.set_zlim(lo[2], hi[2])
        ax.set_box_aspect(hi - lo)
        ax.view_init(elev=15, azim=-60)
        ax.set_axis_off()
        fig.colorbar(pc, ax=ax, label=label, shrink=0.6)
    fig.tight_layout()
    fig.savefig(f"{out}/heart_3d.png", dpi=120)
    print(f"wrote {out}/short_axis.png and {out}/heart_3d.png")


if __name__ == "__main__":
    main()
