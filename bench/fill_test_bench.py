"""How well the virtual lab's fill test predicts the full-scale DEM silo's lateral pressure ratio.

For each disc material and each drop height: the fill test (its defaults: a silo of 50 mean
diameters with 2000 discs, filled at the silo's impact speed and feed flux,
calibration_probe_bench fill) over several seeds, and the
full-scale DEM silo of exercise 2's geometry filled with the same discs (silo run with a
dem.discs_file) over a few seeds: its slice lateral ratio (the same estimator as the fill test,
dem/filled_state.hpp) and its Janssen fit. Writes a Markdown table.

Usage: python3 bench/fill_test_bench.py --build build --out bench/fill_test_results.md
           [--lab-seeds 6] [--silo-seeds 3] [--count 5000]
"""
import argparse
import math
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

import h5py

# name: (friction, wall friction, rolling resistance, k_n N/m per m)
MATERIALS = {
    "Table 3 cobbles": (1.0, 0.5, 0.0, 1.0e7),
    "discs calibrated to Table 1 (run K)": (0.8, 0.324, 0.846, 7.11e6),
    "low friction, rolling resistance": (0.3, 0.2, 0.3, 1.0e7),
}


def discs_toml(mu, mu_w, mu_r, kn):
    return ("[discs]\nname = \"bench\"\ndensity = 1607\ndiameter = 0.1\ncov = 0.2\ntruncation = 2\n"
            f"kn = {kn}\nks_over_kn = 0.1\nfriction = {mu}\nwall_friction = {mu_w}\nrolling_friction = {mu_r}\n"
            "wall_rolling_friction = 0\nwall_stiffness_ratio = 1.5\nrestitution = 0.3\ncs_ratio = 0.1\n"
            "rolling_stiffness_factor = 2.25\nrolling_damping = 0\ntime_step_fraction = 0.15\n")


def mean_se(v):
    m = statistics.fmean(v)
    se = statistics.stdev(v) / math.sqrt(len(v)) if len(v) > 1 else float("nan")
    return m, se


def fill_test(build, micro, drop, seeds):
    mu, mu_w, mu_r, kn = micro
    cmd = [os.path.join(build, "bench", "calibration_probe_bench"), "fill", f"mu={mu}", f"mu_w={mu_w}",
           f"mu_r={mu_r}", f"kn={kn}", f"seeds={seeds}", f"drop={drop}"]
    t0 = time.process_time()
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    k = [float(x) for x in re.findall(r"K_fill ([-0-9.]+),", out)]
    mw = [float(x) for x in re.findall(r"mu_fill ([-0-9.]+),", out)]
    cpu = [float(x) for x in re.findall(r"CPU ([0-9.]+) s", out)]
    return k, mw, statistics.fmean(cpu)


def silo(build, micro, slot, seeds, count, work):
    discs = os.path.join(work, "discs.toml")
    with open(discs, "w") as f:
        f.write(discs_toml(*micro))
    k, kj, mw, h, cpu = [], [], [], [], []
    for seed in range(1, seeds + 1):
        res = os.path.join(work, f"silo-{seed}.h5")
        cmd = [os.path.join(build, "bin", "silo"), "run", "data/exercises/ex2_fill_dem.toml", "-o", res,
               "--threads", "1", "--seed", str(seed), "--no-plot", "--set", f"dem.particles.count={count}",
               "--set", f"dem.discs_file={discs}", "--set", f"dem.fill.slot_height={slot}",
               "--set", "dem.output.checkpoint=false"]
        subprocess.run(cmd, check=True, capture_output=True, text=True)
        with h5py.File(res, "r") as f:
            s = {n: float(d[()][0]) for n, d in f["scalars"].items()}
        k.append(s["lateral_pressure_ratio"])
        kj.append(s.get("janssen_k", float("nan")))
        mw.append(s["wall_friction_global"])
        h.append(s["surface_height_mean"])
        cpu.append(s["simulation_cpu_s"])
    return k, kj, mw, statistics.fmean(h), statistics.fmean(cpu)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--out", default="bench/fill_test_results.md")
    ap.add_argument("--lab-seeds", type=int, default=6)
    ap.add_argument("--silo-seeds", type=int, default=3)
    ap.add_argument("--count", type=int, default=5000)
    a = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as work:
        for name, micro in MATERIALS.items():
            # Slot at the top of the 25 m walls, and at 12 m: a fill about 10 m high (5000 discs).
            for slot in (25.0, 12.0):
                k_s, kj_s, mw_s, h, cpu_s = silo(a.build, micro, slot, a.silo_seeds, a.count, work)
                drop = slot - 0.5 * h  # the drop at mid-filling, as silo pipeline hands it to the test
                k_l, mw_l, cpu_l = fill_test(a.build, micro, drop, a.lab_seeds)
                rows.append((name, slot, drop, mean_se(k_l), mean_se(mw_l), mean_se(k_s), mean_se(kj_s),
                             mean_se(mw_s), cpu_l, cpu_s))
                print(rows[-1], flush=True)
    lines = ["# The fill test against the full-scale DEM silo", "",
             f"`python3 bench/fill_test_bench.py --build {a.build} --out {a.out} --lab-seeds {a.lab_seeds} "
             f"--silo-seeds {a.silo_seeds} --count {a.count}`", "",
             "Fill test: 2000 discs in a silo of 50 mean diameters (5 m) filled at the silo's impact speed (the drop "
             "at mid-filling) through a slot of 0.3 of its width at the silo's feed flux, "
             "feed flux, settled, read by the slice equilibrium between 20% and 80% of its height. Silo: exercise 2 "
             f"(W = 5 m), {a.count} discs of the same material filled through the 1.5 m slot at the slot height "
             "given, 5 m/s, 4000 kg/s/m. Mean +- standard error over the seeds.", "",
             "| material | slot (m) | drop at mid-fill (m) | K_fill (test) | mu_fill (test) | K slice (silo) | "
             "Janssen k (silo) | wall friction (silo) | K_fill - K silo | CPU test / silo (s) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for name, slot, drop, kl, mwl, ks, kj, mws, cl, cs in rows:
        diff = kl[0] - ks[0]
        se = math.hypot(kl[1], ks[1])
        lines.append(f"| {name} | {slot:g} | {drop:.1f} | {kl[0]:.3f} +- {kl[1]:.3f} | {mwl[0]:.3f} +- {mwl[1]:.3f} | "
                     f"{ks[0]:.3f} +- {ks[1]:.3f} | {kj[0]:.3f} +- {kj[1]:.3f} | {mws[0]:.3f} +- {mws[1]:.3f} | "
                     f"{diff:+.3f} +- {se:.3f} | {cl:.1f} / {cs:.1f} |")
    with open(a.out, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("wrote", a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
