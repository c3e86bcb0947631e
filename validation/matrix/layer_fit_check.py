#!/usr/bin/env python3
"""The DEM drum's layer measurements, checked from the stored summaries (issue 12, session 9;
validation/dem_scenes/NOTES.md "Session 9").  No DEM is rerun: the JSONs keep the scene's fit
result and the phase average's centre-column profile, not the velocity record itself.

For every stored matrix run (validation/matrix/dem*/<point>.json):
  delta_chord  dem_summary.layer_thickness: depth below the CHORD of the first zero of the
               particle-count mean velocity (report.cpp flowing_layer);
  delta_surf   phase.layer_thickness_centre: from the phi_bed/2 SURFACE, volume-weighted, 1-d column
               at phase.centre_xi (phase.cpp PhaseAverage::layer);
  surf         phase.surface_centre: the surface's height above the chord, so that
               delta_surf ~ delta_chord + surf (two references, not a bug);
  bins         bin centres (0.5 d bins) the shear-rate fit used: those in [0.2, 0.8] delta_chord
               (recomputed from delta_chord; 3 bins = 1 residual dof);
  gd_fit       dem_summary.layer_shear_rate (+- its residual SE);
  gd_flux      2 q / (phi_bed delta_surf^2): the uniform shear rate a linear profile of depth
               delta_surf would need to carry the measured centre-column flux q (an independent,
               dilation-biased estimate; it is below gd_fit at every point);
  q/q_sb       q over the upstream flux a bed in solid-body rotation at the drum's omega carries
               below the layer base: phi_bed omega (R^2 - r_b^2) / 2, r_b = h - (surf - delta_surf)
               (steady mass balance through the vertical cut at mid chord; < 1 where the bed
               lags the wall or a creeping zone carries the return).
Then per point the mean, sample sd and SE of the mean of gd_fit over seeds (dem, dem_seed2,
dem_seed3: same case, different tumbler.seed; dem_dt0* are other time steps, left out).
  /usr/bin/python3 validation/matrix/layer_fit_check.py  ->  validation/matrix/layer_fit_check.md
"""
import glob, json, math, os, re, statistics

from layer_kinematics import chord  # half chord L and axis height h of the drum section at a fill

HERE = os.path.dirname(os.path.abspath(__file__))
R, D = 0.030, 0.003


def main():
    rows, by_point = [], {}
    for f in sorted(glob.glob(os.path.join(HERE, "dem*", "*.json"))):
        if not re.fullmatch(r"[a-z0-9]+_r\d\d_f\d\d\.json", os.path.basename(f)): continue
        d = json.load(open(f))["dem_summary"]
        ph = d["phase"]
        rpm = float(re.search(r"rpm = ([0-9.]+)", d["case_resolved_toml"]).group(1))
        w = 2 * math.pi * rpm / 60
        L, h = chord(d["fill"])
        phib = d["phi_bed"]
        dc, ds, s, q = d["layer_thickness"], ph["layer_thickness_centre"][0], ph["surface_centre"][0], ph["layer_flux_centre"][0]
        bins = sum(1 for k in range(40) if 0.2 * dc <= (k + 0.5) * 0.5 * D <= 0.8 * dc)
        rb = h - (s - ds)
        qsb = phib * w / 2 * (R * R - rb * rb)
        se = d["layer_shear_rate_se"]
        run = os.path.relpath(f, HERE)
        pid = os.path.basename(f)[:-5]
        rows.append(f"| {run} | {d['fill']:.3f} | {rpm:g} | {1e3 * dc:.2f} | {1e3 * ds:.2f} | {1e3 * s:.2f} | {1e3 * (ds - dc - s):+.2f} | "
                    f"{bins} | {d['layer_shear_rate']:.2f} +- {se if se is not None else float('nan'):.2f} | "
                    f"{2 * q / (phib * ds * ds):.2f} | {q / qsb:.2f} | {d['dynamic_angle_sd']:.2f} |")
        if os.path.dirname(run) in ("dem", "dem_seed2", "dem_seed3"):
            by_point.setdefault(pid, []).append(d["layer_shear_rate"])
    out = ["DEM layer measurements from the stored summaries (written by layer_fit_check.py; see its header)", "",
           "| run | fill | rpm | delta_chord mm | delta_surf mm | surf mm | delta_surf - delta_chord - surf mm | bins | gd_fit 1/s | gd_flux 1/s | q/q_sb | angle sd deg |",
           "|" + "---|" * 12] + rows + ["", "| point | seeds | gd_fit mean | sd over seeds | SE of the mean (sd/sqrt n) |", "|---|---|---|---|---|"]
    for pid, v in sorted(by_point.items()):
        sd = statistics.stdev(v) if len(v) > 1 else float("nan")
        out.append(f"| {pid} | {len(v)} | {statistics.mean(v):.2f} | {sd:.2f} | {sd / math.sqrt(len(v)):.2f} |")
    text = "\n".join(out) + "\n"
    open(os.path.join(HERE, "layer_fit_check.md"), "w").write(text)
    print(text)


if __name__ == "__main__":
    main()
