#!/usr/bin/env python3
"""Layer kinematics of the continuum's layer-bed exchanges against the DEM's measured layer
(issue 12, session 9).  For every matrix point: the DEM's mid-chord layer thickness (surface at
phi_bed/2 to the first u <= 0 below it, phase.layer_thickness_centre) and its downstream solids
flux there (phase.layer_flux_centre) divided by phi_bed (the continuum is incompressible at the
bed's packing), against each exchange's lab-frame layer depth and downstream flux at xi = 0, at
the model's own gamma_dot (results.csv gdot_model, the mu-of-I angle law):

  thin-layer       delta0 = L sqrt(omega/gdot),   q = omega L^2 / 2
  mass-consistent  delta0 as thin-layer,          q = (omega/2)(L^2 - 2 h delta0 - delta0^2)   (D2)
  balanced-depth         q = gdot delta^2 / 2 = (omega/2)(L^2 - 2 h delta - delta^2) solved for delta
                   (the D2 balance at the layer's own shear rate; NOTES Session 9)
  continuous       velocity continuous with the bed (solid body + (gdot - omega)(y + delta));
                   lab-frame zero at z = omega (h + delta)/gdot above y = -delta; not implemented,
                   shown as the analysis the data point to.
DEM q/(gdot_dem depth^2/2) is the solids fraction a linear profile at the DEM's own shear rate
and depth would need to carry its measured flux (the layer's dilation: not a kinematic quantity).
gdot_eff: the model's mid-chord shear rate -2 psi_b/delta^2 (mass-consistent: gdot s_b(0); the others gdot),
against the DEM's layer_shear_rate (its centre-column fit over 0.2-0.8 of its depth).
Also the whole thickness profile: rms over the DEM's columns with |xi| < 0.8 L of
(model lab-frame depth - DEM depth).
  /usr/bin/python3 validation/matrix/layer_kinematics.py   ->  validation/matrix/layer_kinematics.md
"""
import csv, json, math, os, sys

HERE = os.path.dirname(os.path.abspath(__file__))
R = 0.030


def chord(fill):
    lo, hi = 0.0, 2 * math.pi
    for _ in range(200):
        m = 0.5 * (lo + hi)
        if (m - math.sin(m)) / (2 * math.pi) < fill: lo = m
        else: hi = m
    th = 0.5 * (lo + hi)
    return R * math.sin(th / 2), R * math.cos(th / 2)


def depth_bedflux(x, L, h, w, g):
    return (-w * h + math.sqrt(w * w * h * h + w * (g + w) * max(0.0, L * L - x * x))) / (g + w)


def models(x, L, h, w, g):
    """lab-frame depth and downstream bulk flux at x for each exchange"""
    d0 = L * math.sqrt(w / g)
    dt = d0 * math.sqrt(max(0.0, 1 - (x / L) ** 2))
    out = {}
    out["thin-layer"] = (dt, 0.5 * w * (L * L - x * x))
    out["mass-consistent"] = (dt, max(0.0, 0.5 * w * (L * L - x * x - 2 * h * dt - dt * dt)))
    db = min(depth_bedflux(x, L, h, w, g), dt) if h < 0 else depth_bedflux(x, L, h, w, g)
    out["balanced-depth"] = (db, 0.5 * w * (L * L - x * x - 2 * h * db - db * db))
    dc = math.sqrt(w / (g - w) * max(0.0, L * L - x * x))
    z0 = min(dc, w * (h + dc) / g)
    lab = dc - z0
    out["continuous"] = (lab, 0.5 * g * lab * lab)
    return out


def main():
    rows = list(csv.DictReader(open(os.path.join(HERE, "results.csv"))))
    names = ["thin-layer", "mass-consistent", "balanced-depth", "continuous"]
    lines = ["| point | fill | h/L | gdot model / DEM | DEM depth mm | " + " | ".join(n + " depth" for n in names) +
             " | DEM q/(wL^2/2) (/phi_bed) | DEM q/(gdot_dem depth^2/2) | " + " | ".join(n + " q" for n in names) + " | " +
             " | ".join(n + " rms depth mm" for n in names) + " | " +
             " | ".join(n + " gdot_eff" for n in names) + " |",
             "|" + "---|" * (5 + 2 * len(names) + 2 + 2 * len(names))]
    gerr = {n: [] for n in names}
    err = {n: [] for n in names}
    qerr = {n: [] for n in names}
    prof = {n: [] for n in names}
    for r in rows:
        pid = r["id"]
        d = json.load(open(os.path.join(HERE, "dem", pid + ".json")))["dem_summary"]
        ph = d["phase"]
        w = 2 * math.pi * float(r["rpm"]) / 60
        fill = float(d["fill"])
        L, h = chord(fill)
        g = float(r["gdot_model"])
        phib = float(d["phi_bed"])
        ddem = ph["layer_thickness_centre"][0]
        qdem = ph["layer_flux_centre"][0] / phib / (0.5 * w * L * L)
        xc = ph["centre_xi"]
        m = models(xc, L, h, w, g)
        gd = float(r["gdot_dem"])
        geff = {n: (2 * m[n][1] / m[n][0] ** 2 if n != "continuous" else g) for n in names}  # -2 psi_b / delta^2
        for n in names:
            gerr[n].append(geff[n] / gd - 1)
            err[n].append(m[n][0] - ddem)
            qerr[n].append(m[n][1] / (0.5 * w * L * L) - qdem)
            xs, ts = ph["profiles"]["xi"], ph["profiles"]["layer_thickness"][0]
            sq = [(models(x, L, h, w, g)[n][0] - t) ** 2 for x, t in zip(xs, ts) if t is not None and abs(x) < 0.8 * L]
            prof[n].append(math.sqrt(sum(sq) / len(sq)))
        lines.append(f"| {pid} | {fill:.3f} | {h / L:+.3f} | {g:.1f} / {float(r['gdot_dem']):.1f} | {1e3 * ddem:.2f} | " +
                     " | ".join(f"{1e3 * m[n][0]:.2f}" for n in names) + f" | {qdem:.3f} | {ph['layer_flux_centre'][0] / (0.5 * float(r['gdot_dem']) * ddem * ddem):.3f} | " +
                     " | ".join(f"{m[n][1] / (0.5 * w * L * L):.3f}" for n in names) + " | " +
                     " | ".join(f"{1e3 * prof[n][-1]:.2f}" for n in names) + " | " +
                     " | ".join(f"{geff[n]:.1f}" for n in names) + " |")
    lines.append("")
    for n in names:
        me = sum(abs(e) for e in err[n]) / len(err[n])
        mq = sum(abs(e) for e in qerr[n]) / len(qerr[n])
        mp = sum(prof[n]) / len(prof[n])
        lines.append(f"- {n}: mean |depth - DEM| at mid chord {1e3 * me:.2f} mm (mean signed {1e3 * sum(err[n]) / len(err[n]):+.2f}); "
                     f"mean |q - DEM| {mq:.3f} of omega L^2/2 (signed {sum(qerr[n]) / len(qerr[n]):+.3f}); "
                     f"mean rms depth over |xi| < 0.8 L {1e3 * mp:.2f} mm; "
                     f"mid-chord shear rate / DEM's - 1: mean |.| {sum(abs(e) for e in gerr[n]) / len(gerr[n]):.2f}, "
                     f"without s50_r17_f20 (DEM 5.2 1/s) {sum(abs(e) for e, r in zip(gerr[n], rows) if r['id'] != 's50_r17_f20') / (len(rows) - 1):.2f}")
    text = "\n".join(lines) + "\n"
    open(os.path.join(HERE, "layer_kinematics.md"), "w").write(
        "Layer kinematics against the DEM (written by layer_kinematics.py; see its header)\n\n" + text)
    print(text)


if __name__ == "__main__":
    main()
