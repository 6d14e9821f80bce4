"""Compares a built-in and a LAMMPS ensemble of the same DEM silo scene (bench/dem_lammps_crosscheck.sh)
and writes the report. Checks:

- the steady flow rate: the two ensemble means within 5 % (issue's criterion);
- the filled wall pressure profile (/profiles/filled/dem_mean_cg, both walls' mean, coarse-grained):
  the fraction of the heights between 10 % and 90 % of the fill where each engine's ensemble mean
  lies inside the other's 5-95 % band; the check asks for at least 90 % (a mean from the same
  distribution lies inside a 5-95 % band nearly everywhere; the band of few members is narrow,
  so this is demanding for 4 members and fair for 8).
"""
import argparse
import sys

import h5py
import numpy as np


def profile(f, name):
    g = f["/profiles/filled/dem_mean_cg"]
    return np.asarray(g["z"]), np.asarray(g[name])


def inside_fraction(mean_file, band_file):
    zm, pm = profile(mean_file, "normal")
    zb, lo = profile(band_file, "normal_p05")
    _, hi = profile(band_file, "normal_p95")
    h0 = min(float(mean_file["/scalars/surface_height_mean"][()]), float(band_file["/scalars/surface_height_mean"][()]))
    sel = (zm >= 0.1 * h0) & (zm <= 0.9 * h0) & (zm >= zb.min()) & (zm <= zb.max())
    lo_i, hi_i = np.interp(zm[sel], zb, lo), np.interp(zm[sel], zb, hi)
    return float(np.mean((pm[sel] >= lo_i) & (pm[sel] <= hi_i))) if sel.any() else 0.0


def scalar(f, name):
    return float(f["/scalars/" + name][()])


def times(path):
    wall, user, sys_ = (float(v) for v in open(path).read().split()[:3])
    return wall, user + sys_


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("builtin")
    ap.add_argument("lammps")
    ap.add_argument("--builtin-time")
    ap.add_argument("--lammps-time")
    ap.add_argument("--commands", nargs=2)
    ap.add_argument("--load", nargs=2)
    ap.add_argument("--nproc")
    ap.add_argument("--lammps-version", default="")
    ap.add_argument("--out")
    a = ap.parse_args()
    fb, fl = h5py.File(a.builtin, "r"), h5py.File(a.lammps, "r")
    qb, ql = scalar(fb, "flow_rate_mass"), scalar(fl, "flow_rate_mass")
    rel = abs(ql - qb) / qb
    in_lb, in_bl = inside_fraction(fl, fb), inside_fraction(fb, fl)
    members = int(fb.attrs.get("ensemble_members", 1)), int(fl.attrs.get("ensemble_members", 1))
    ok_rate, ok_prof = rel <= 0.05, min(in_lb, in_bl) >= 0.9
    rows = [("steady flow rate, kg/s/m (ensemble mean)", "%.1f" % qb, "%.1f" % ql, "%.1f %% (<= 5 %%)" % (100 * rel)),
            ("flow rate 5-95 % band", "%.1f-%.1f" % (scalar(fb, "flow_rate_mass_p05"), scalar(fb, "flow_rate_mass_p95")),
             "%.1f-%.1f" % (scalar(fl, "flow_rate_mass_p05"), scalar(fl, "flow_rate_mass_p95")), ""),
            ("filled mean profile inside the other's band (10-90 % of H0)", "%.0f %%" % (100 * in_bl),
             "%.0f %%" % (100 * in_lb), "both >= 90 %"),
            ("surface height H0, m", "%.3f" % scalar(fb, "surface_height_mean"), "%.3f" % scalar(fl, "surface_height_mean"), ""),
            ("porosity", "%.4f" % scalar(fb, "porosity"), "%.4f" % scalar(fl, "porosity"), ""),
            ("lateral pressure ratio K", "%.3f" % scalar(fb, "lateral_pressure_ratio"),
             "%.3f" % scalar(fl, "lateral_pressure_ratio"), ""),
            ("equilibrium error abs(W - B - F_w) / W", "%.1e" % scalar(fb, "equilibrium_error"),
             "%.1e" % scalar(fl, "equilibrium_error"), ""),
            ("members", str(members[0]), str(members[1]), "")]
    if a.builtin_time and a.lammps_time:
        (wb, cb), (wl, cl) = times(a.builtin_time), times(a.lammps_time)
        rows.append(("ensemble wall / CPU time, s", "%.0f / %.0f" % (wb, cb), "%.0f / %.0f" % (wl, cl), ""))
    verdict = "PASS" if ok_rate and ok_prof else "FAIL"
    lines = ["# DEM cross-engine check: built-in engine against LAMMPS (bench/dem_lammps_crosscheck.sh)", "",
             "| figure | built-in | LAMMPS | criterion |", "|---|---|---|---|"]
    lines += ["| %s | %s | %s | %s |" % r for r in rows]
    lines += ["", "Verdict: **%s** (flow rate %s, profiles %s)." % (
        verdict, "ok" if ok_rate else "outside 5 %", "ok" if ok_prof else "outside the bands"), ""]
    if a.commands:
        lines += ["Commands:", "", "    " + a.commands[0], "    " + a.commands[1], ""]
    if a.load:
        lines += ["Load average (1, 5, 15 min) before: %s; after: %s, on %s cores; %s. Timings on a shared "
                  "machine are upper bounds (the CPU time beside the wall time)." % (
                      a.load[0], a.load[1], a.nproc, a.lammps_version.strip()), ""]
    text = "\n".join(lines)
    print(text)
    if a.out:
        open(a.out, "w").write(text)
    sys.exit(0 if verdict == "PASS" else 1)


if __name__ == "__main__":
    main()
