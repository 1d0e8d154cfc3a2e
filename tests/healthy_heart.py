"""The shipped healthy beat (`heart simulate --config meshes/healthy.toml`, the
default biventricular heart) against published adult ranges, for both
circulations:

- LV: ejection fraction 50-70 % (Lang et al., J Am Soc Echocardiogr 28:1,
  2015: normal 52-72 % in men, 54-74 % in women), peak pressure 90-140 mmHg
  (the normal LV systolic pressure of catheterisation, Grossman & Baim's
  Cardiac Catheterization, 8th ed., 2014), a normal blood pressure, above
  hypotension (90/60 mmHg) and below high-normal (130/85 mmHg; ESC/ESH
  guidelines, Eur Heart J 39:3021, 2018): the aortic minimum within 60-85 mmHg
  and its maximum within 90-130 mmHg; isovolumic contraction 20-59 ms,
  ejection 248-336 ms and isovolumic relaxation 59-134 ms (the 95 % prediction
  intervals of 1969 healthy adults by tissue Doppler, Alhakak et al., the
  Copenhagen City Heart Study, Clin Res Cardiol);
- RV and lungs: the mean pulmonary arterial pressure over the beat within
  8-20 mmHg (above 20 is pulmonary hypertension, ESC/ERS guidelines, Eur
  Heart J 43:3618, 2022; healthy subjects at rest 14.0 +- 3.3 mmHg, Kovacs et
  al., Eur Respir J 34:888, 2009), the peak RV pressure 15-35 mmHg (at least
  the lower end of the normal RV systolic pressure of catheterisation,
  15-30 mmHg, Grossman & Baim; at most the upper limit of a normal systolic
  pulmonary pressure, Rudski et al., J Am Soc Echocardiogr 23:685, 2010);
- the two in series: the RV's stroke volume within 10 % of the LV's. A
  steady circulation moves the same blood through both; the model's atria
  are fixed pressures, which do not make it so.

usage: healthy_heart.py HEART HEALTHY_TOML"""
import csv
import json
import subprocess
import sys
import tempfile

MMHG_PER_KPA = 1 / 0.133322


def main():
    heart, config = sys.argv[1:3]
    failures = []

    def within(name, value, low, high):
        ok = low <= value <= high
        print(f"{'ok  ' if ok else 'FAIL'} {name}: {value:.4g} (range {low}-{high})")
        if not ok:
            failures.append(name)

    with tempfile.TemporaryDirectory() as work:
        subprocess.run([heart, "simulate", "--config", config, "--out", f"{work}/beat"],
                       check=True, stdout=subprocess.DEVNULL)
        with open(f"{work}/beat/summary.json") as f:
            summary = json.load(f)
        with open(f"{work}/beat/hemodynamics.csv") as f:
            rows = list(csv.DictReader(f))

    lv, rv = summary["lv"], summary["rv"]
    within("LV ejection fraction (%)", lv["ef_percent"], 50, 70)
    within("peak LV pressure (mmHg)", lv["peak_pressure_kpa"] * MMHG_PER_KPA, 90, 140)
    within("aortic minimum (mmHg)", lv["arterial_pressure_kpa"]["min"] * MMHG_PER_KPA, 60, 85)
    within("aortic maximum (mmHg)", lv["arterial_pressure_kpa"]["max"] * MMHG_PER_KPA, 90, 130)
    # Durations are whole steps; 1e-9 ms of round-off in their sums.
    for phase, low, high in [("isovolumetric_contraction", 20, 59), ("ejection", 248, 336),
                             ("isovolumetric_relaxation", 59, 134)]:
        within(f"LV {phase} (ms)", round(lv["phase_ms"][phase], 6), low, high)
    # The steps are equal, so the time mean is the mean of the rows.
    pulmonary = [float(r["p_ar_pul_kpa"]) for r in rows]
    within("mean pulmonary arterial pressure (mmHg)",
           sum(pulmonary) / len(pulmonary) * MMHG_PER_KPA, 8, 20)
    within("peak RV pressure (mmHg)", rv["peak_pressure_kpa"] * MMHG_PER_KPA, 15, 35)
    within("RV / LV stroke volume", rv["sv_ml"] / lv["sv_ml"], 0.9, 1.1)

    if failures:
        print(f"{len(failures)} outside their ranges: {', '.join(failures)}")
        sys.exit(1)


if __name__ == "__main__":
    main()
