#!/usr/bin/python3
"""The paper's fig. 9 for one or more runs of `heart simulate`, overlaid:
LV volume, pressures (ventricle and artery), pressure-volume loop, and flows.

usage: plot_beat.py OUTPUT.png LABEL=DIR [LABEL=DIR ...]"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0] if not k.startswith("phase")}


def main():
    out, runs = sys.argv[1], [a.split("=", 1) for a in sys.argv[2:]]
    fig, ax = plt.subplots(2, 2, figsize=(11, 8))
    for (label, folder), style in zip(runs, ["-", "--", ":", "-."]):
        h = read(f"{folder}/hemodynamics.csv")
        t = [1e3 * x for x in h["t_s"]]
        ax[0, 0].plot(t, h["v_lv_ml"], "C0" + style, label=f"LV {label}")
        if max(h["v_rv_ml"]) > 0:
            ax[0, 0].plot(t, h["v_rv_ml"], "C3" + style, label=f"RV {label}")
        ax[0, 1].plot(t, h["p_lv_kpa"], "C0" + style, label=f"LV {label}")
        ax[0, 1].plot(t, h["p_ar_sys_kpa"], "C1" + style, label=f"aorta {label}")
        ax[1, 0].plot(h["v_lv_ml"], h["p_lv_kpa"], "C0" + style, label=f"LV {label}")
        ax[1, 1].plot(t, h["q_lv_ml_per_s"], "C0" + style, label=f"LV outflow {label}")
    ax[0, 0].set(xlabel="t (ms)", ylabel="volume (ml)", title="cavity volumes")
    ax[0, 1].set(xlabel="t (ms)", ylabel="pressure (kPa)", title="pressures")
    ax[1, 0].set(xlabel="LV volume (ml)", ylabel="LV pressure (kPa)", title="pressure-volume loop")
    ax[1, 1].set(xlabel="t (ms)", ylabel="flow (ml/s)", title="flows (+ ejection, - filling)")
    for a in ax.flat:
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
