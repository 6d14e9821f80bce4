"""The same small DEM silo in both engines (`silo run --engine builtin` and `--engine lammps
--ranks 2`), checked by what must hold whatever the engine:

- vertical equilibrium as a conservation law: the weight less the base and wall support equals
  minus the sum of the discs' net forces, W - B - F_w + sum f_y = 0. The pair forces cancel in
  pairs (Newton's third law), so the identity holds to round-off, about 1e-12 W for a few hundred
  forces summed in doubles (the dumps carry 17 digits); 1e-9 W leaves room for the summation
  order. It fails if a wall contact is lost, attached to the wrong wall or read with the wrong sign.
- the settled fill is in equilibrium: |W - B - F_w| / W below 1e-2, what the inertia of discs that
  still rattle under the settling threshold (ke < 1e-4 m g d per disc) leaves after the window's
  averaging (both engines measure a few 1e-4 here);
- the same feed: the same discs (count and mass, to round-off in the densities);
- the same fill: the mean surface within one mean diameter (a random packing of the same discs
  differs by less than one layer of discs at its top), and the lateral pressure ratio K of each
  engine within 0.15 of the other's (the small silo's K scatters by about 0.05 between seeds).

With --discharge the silo gets an outlet of 4 diameters and discharges after the fill (the
--set keys below); then also:

- the discs are conserved in each engine: initial = removed + remaining;
- the steady flow rates of the two engines agree within 25 %: single discharges of 400 discs
  through a 4-diameter outlet scatter by about 10 % between runs (13.0 and 14.3 kg/s/m measured
  here), and 25 % is two and a half such scatters, while a gate that did not open, a wrong
  opening or a removal that does not count reads 0 or far off.

Usage: lammps_crosscheck.py SILO SCENE WORKDIR MEAN_DIAMETER_M [--discharge]
"""
import json
import os
import shutil
import subprocess
import sys


DISCHARGE = ["--set", "geometry.outlet_width=0.04", "--set", "dem.discharge.enabled=true",
             "--set", "dem.discharge.removal_depth=0.05", "--set", "dem.discharge.max_time=1.5",
             "--set", "dem.discharge.instants=[0.2,0.5]", "--set", "dem.discharge.cell=0.02",
             "--set", "dem.discharge.stall_time=0.3"]


def run(silo, scene, out, *extra):
    cmd = [silo, "run", scene, "-o", out, "--no-plot", "--threads", "1", *extra]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("FAILED: %s\n%s" % (" ".join(cmd), r.stderr[-3000:]))
    return json.loads(subprocess.run([silo, "show", "--json", out], capture_output=True, text=True,
                                     check=True).stdout)


def main():
    silo, scene, work = sys.argv[1:4]
    d_mean = float(sys.argv[4])
    discharge = "--discharge" in sys.argv[5:]
    more = DISCHARGE if discharge else []
    if shutil.which("lmp") is None:
        sys.exit("FAILED: lmp is not installed: the Debian package lammps is needed (.ci/debian-packages.txt)")
    os.makedirs(work, exist_ok=True)
    runs = {"builtin": run(silo, scene, os.path.join(work, "builtin.h5"), *more),
            "lammps": run(silo, scene, os.path.join(work, "lammps.h5"), "--engine", "lammps", "--ranks", "2", *more)}
    bad = []
    for name, r in runs.items():
        s = r["scalars"]
        w, b, f, net = s["weight"], s["base_force"], s["wall_vertical_force"], s["equilibrium_net_force"]
        identity = abs(w - b - f + net) / w
        print("%-8s W %.6g B %.6g F_w %.6g net %.3g: identity %.2e, equilibrium error %.2e, H0 %.4f, K %.3f"
              % (name, w, b, f, net, identity, s["equilibrium_error"], s["surface_height_mean"],
                 s["lateral_pressure_ratio"]))
        if identity > 1e-9:
            bad.append("%s: W - B - F_w + sum f_y = %.3e W, above 1e-9" % (name, identity))
        if s["equilibrium_error"] > 1e-2:
            bad.append("%s: equilibrium error %.3e above 1e-2" % (name, s["equilibrium_error"]))
    sb, sl = runs["builtin"]["scalars"], runs["lammps"]["scalars"]
    engine = runs["lammps"]["provenance"].get("engine")
    if engine != "lammps":
        bad.append("the LAMMPS result's provenance says engine = %r" % engine)
    if sb["particles"] != sl["particles"] or abs(sb["weight"] - sl["weight"]) > 1e-9 * sb["weight"]:
        bad.append("not the same discs: %g / %g discs, weight %.9g / %.9g" % (
            sb["particles"], sl["particles"], sb["weight"], sl["weight"]))
    if abs(sb["surface_height_mean"] - sl["surface_height_mean"]) > d_mean:
        bad.append("mean surfaces %.4f and %.4f m differ by more than a mean diameter" % (
            sb["surface_height_mean"], sl["surface_height_mean"]))
    if abs(sb["lateral_pressure_ratio"] - sl["lateral_pressure_ratio"]) > 0.15:
        bad.append("lateral pressure ratios %.3f and %.3f differ by more than 0.15" % (
            sb["lateral_pressure_ratio"], sl["lateral_pressure_ratio"]))
    if discharge:
        for name, r in runs.items():
            s = r["scalars"]
            if s["discharge_initial_particles"] != s["discharge_removed_particles"] + s["discharge_remaining_particles"]:
                bad.append("%s: discs not conserved in the discharge" % name)
        qb, ql = sb["flow_rate_mass"], sl["flow_rate_mass"]
        print("steady flow rate: builtin %.3f, lammps %.3f kg/s/m" % (qb, ql))
        if not (qb > 0 and abs(ql - qb) <= 0.25 * qb):
            bad.append("steady flow rates %.3f and %.3f kg/s/m differ by more than 25 %%" % (qb, ql))
    if bad:
        sys.exit("FAILED:\n  " + "\n  ".join(bad))
    print("ok")


if __name__ == "__main__":
    main()
