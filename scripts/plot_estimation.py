#!/usr/bin/python3
"""Plots of an estimation (`heart estimate`): sigma_0 per group against the
Gauss-Newton iteration, truth dashed (the paper's fig. 10c), and AHA
bull's-eyes of the estimated sigma_0, and of the truth and the error when the
observations carry a truth. Segments outside every group are grey. Prints
the estimate of each group against the truth.

usage: plot_estimation.py EST_DIR [OUTPUT_PREFIX]   (default EST_DIR/)"""
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Wedge  # noqa: E402


def sector(segment):
    """(inner radius, outer radius, start angle, end angle in degrees) of an
    AHA segment on the bull's-eye: anterior up, septum left (Cerqueira 2002)."""
    if segment == 17:
        return 0.0, 0.25, 0.0, 360.0
    if segment <= 12:
        ring, k = (0.75, 1.0) if segment <= 6 else (0.5, 0.75), (segment - 1) % 6
        start = 60.0 + 60.0 * k  # 1 and 7 anterior, then counter-clockwise
        return ring[0], ring[1], start, start + 60.0
    k = segment - 13  # 13 anterior, 14 septal, 15 inferior, 16 lateral
    return 0.25, 0.5, 45.0 + 90.0 * k, 135.0 + 90.0 * k


def bullseye(ax, values, title, unit, cmap, vmin, vmax):
    norm = matplotlib.colors.Normalize(vmin, vmax)
    for s in range(1, 18):
        r0, r1, a0, a1 = sector(s)
        v = values.get(s)
        colour = "0.85" if v is None else plt.get_cmap(cmap)(norm(v))
        ax.add_patch(Wedge((0, 0), r1, a0, a1, width=r1 - r0, facecolor=colour, edgecolor="k"))
        a = math.radians((a0 + a1) / 2)
        r = 0 if s == 17 else (r0 + r1) / 2
        ax.text(r * math.cos(a), r * math.sin(a), f"{s}\n{'' if v is None else f'{v:.3g}'}",
                ha="center", va="center", fontsize=7)
    ax.set(xlim=(-1.05, 1.05), ylim=(-1.05, 1.05), aspect="equal", title=f"{title} ({unit})")
    ax.axis("off")
    plt.colorbar(matplotlib.cm.ScalarMappable(norm, cmap), ax=ax, fraction=0.046)


def per_segment(groups, values):
    return {s: v for g, v in zip(groups, values) if v is not None for s in g}


def main():
    folder = sys.argv[1]
    prefix = sys.argv[2] if len(sys.argv) > 2 else f"{folder}/"
    with open(f"{folder}/estimate.json") as f:
        e = json.load(f)
    groups, names, truth = e["groups"], e["group_names"], e.get("truth_kpa")

    fig, ax = plt.subplots(figsize=(6, 4))
    iterations = [i["iteration"] for i in e["iterations"]]
    for j, name in enumerate(names):
        ax.plot(iterations, [i["sigma0_kpa"][j] for i in e["iterations"]], f"C{j % 10}o-",
                label=name)
        if truth and truth[j] is not None:
            ax.axhline(truth[j], color=f"C{j % 10}", ls="--")
    ax.set(xlabel="Gauss-Newton iteration", ylabel="sigma_0 (kPa)",
           title="convergence of sigma_0 (truth dashed)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(f"{prefix}convergence.png", dpi=110)

    estimated = per_segment(groups, e["sigma0_kpa"])
    panels = [(estimated, "estimated sigma_0", "kPa", "viridis")]
    if truth:
        panels.append((per_segment(groups, truth), "true sigma_0", "kPa", "viridis"))
        panels.append((per_segment(groups, e["error_percent"]), "error", "%", "coolwarm"))
    fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 3.8))
    axes = axes if len(panels) > 1 else [axes]
    top = max(max(p[0].values()) for p in panels[:2])
    for ax, (values, title, unit, cmap) in zip(axes, panels):
        if unit == "%":
            bound = max(1e-9, max(abs(v) for v in values.values()))
            bullseye(ax, values, title, unit, cmap, -bound, bound)
        else:
            bullseye(ax, values, title, unit, cmap, 0, top)
    fig.tight_layout()
    fig.savefig(f"{prefix}bullseye.png", dpi=110)
    print(f"wrote {prefix}convergence.png and {prefix}bullseye.png")
    for j, name in enumerate(names):
        line = f"{name}: sigma_0 {e['sigma0_kpa'][j]:.2f} +- {e['std_kpa'][j] or float('inf'):.2f} kPa"
        if truth and truth[j] is not None:
            line += f" (true {truth[j]:.2f} kPa, error {e['error_percent'][j]:+.2f} %)"
        print(line)


if __name__ == "__main__":
    main()
