#!/usr/bin/env python3
"""What the quick profile of a pipeline costs in accuracy: its answers against the full
profile's, and its cost against the full one's, from the two result folders of the same
commit (`silo pipeline --profile quick -o Q` and `--profile full -o F`).

The quick profile of data/pipelines/default.toml fills the same silo with half the discs
(5000 of the same 0.1 m discs: a fill about half as high), so wall pressures are compared as
functions of the depth below the mean top surface (Janssen's p depends on the depth and the
width only, Janssen 1895), over 10-90 % of the quick fill's depth, the range the consistency
check uses (workflows/src/compare.cpp). Each RMS difference is divided by the full answer's
mean over that range and set beside the full DEM ensemble's own 5-95 % band half-width there,
so that a difference is read against the scatter of the reference itself.

Writes a Markdown section (stdout or -o) and, with --toml, the figures in a table the report
quotes (docs/results.md). Measurement only: nothing here feeds a result file."""
import argparse
import datetime
import math
import os
import sys

import h5py
import numpy as np


def scalar(f, path):
    if path not in f:
        return math.nan
    v = np.asarray(f[path][()]).ravel()
    return float(v[0]) if v.size else math.nan


def ensemble_mean(f, name):
    """Mean and standard error over the members of an ensemble scalar."""
    path = f"/ensemble/scalars/{name}"
    if path not in f:
        return math.nan, math.nan, 0
    v = np.asarray(f[path][()], dtype=float).ravel()
    v = v[np.isfinite(v)]
    if v.size == 0:
        return math.nan, math.nan, 0
    se = float(np.std(v, ddof=1) / math.sqrt(v.size)) if v.size > 1 else math.nan
    return float(np.mean(v)), se, int(v.size)


def profile(f, group):
    """(z, normal, lower, upper) of a profile group; the band is NaN where the file has none."""
    if group not in f:
        return None
    g = f[group]
    z = np.asarray(g["z"][()], dtype=float)
    p = np.asarray(g["normal"][()], dtype=float)
    lo = np.asarray(g["normal_p05"][()], dtype=float) if "normal_p05" in g else np.full_like(p, np.nan)
    hi = np.asarray(g["normal_p95"][()], dtype=float) if "normal_p95" in g else np.full_like(p, np.nan)
    return z, p, lo, hi


def depth_rms(quick, full, h_quick, h_full, band_of=None):
    """RMS of quick - full over 10-90 % of the quick fill's depth, relative to full's mean there;
    with band_of (a full-profile tuple with its band), the mean band half-width over the range too."""
    if quick is None or full is None:
        return math.nan, math.nan, math.nan
    d = np.linspace(0.1 * h_quick, 0.9 * h_quick, 200)
    zq, pq = quick[0], quick[1]
    zf, pf = full[0], full[1]
    oq, of = np.argsort(h_quick - zq), np.argsort(h_full - zf)
    q = np.interp(d, (h_quick - zq)[oq], pq[oq], left=np.nan, right=np.nan)
    r = np.interp(d, (h_full - zf)[of], pf[of], left=np.nan, right=np.nan)
    ok = np.isfinite(q) & np.isfinite(r)
    if ok.sum() < 10:
        return math.nan, math.nan, math.nan
    rms = float(np.sqrt(np.mean((q[ok] - r[ok]) ** 2)))
    mean_full = float(np.mean(np.abs(r[ok])))
    half = math.nan
    if band_of is not None:
        zb = h_full - band_of[0]
        ob = np.argsort(zb)
        lo = np.interp(d, zb[ob], band_of[2][ob], left=np.nan, right=np.nan)
        hi = np.interp(d, zb[ob], band_of[3][ob], left=np.nan, right=np.nan)
        okb = ok & np.isfinite(lo) & np.isfinite(hi)
        if okb.any():
            half = float(np.mean(0.5 * (hi[okb] - lo[okb])))
    return rms, rms / mean_full if mean_full > 0 else math.nan, half


def provenance(folder, stage):
    """The provenance attributes of a stage's result file (workflows/src/ write them)."""
    path = os.path.join(folder, f"{stage}.h5")
    if not os.path.exists(path):
        return {}
    with h5py.File(path, "r") as f:
        if "provenance" not in f:
            return {}
        return {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f["provenance"].attrs.items()}


def stage_time(folder, stage):
    """The stage's wall time as its provenance records it (the report's cost table reads the same)."""
    prov = provenance(folder, stage)
    return float(prov.get("wall_time_s", math.nan))


def commit_of(folder):
    return str(provenance(folder, "fem_fill").get("git_commit", "unknown"))


def member_subsets(f, group, k, h):
    """The error of an ensemble of k members against the whole ensemble of the same run: the
    RMS (over 10-90 % of the fill depth) of the mean of each k-subset minus the mean of all, over
    every subset (itertools.combinations), relative to the whole mean; and the mean 5-95 % band
    half-width of the subsets against the whole's (quantiles as workflows/src/ensemble.cpp, linear)."""
    import itertools
    members = sorted(f["/members"].keys(), key=int) if "/members" in f else []
    ps = []
    for m in members:
        g = f"/members/{m}{group}"
        if g in f:
            ps.append((np.asarray(f[g]["z"][()], float), np.asarray(f[g]["normal"][()], float)))
    n = len(ps)
    if n <= k:
        return math.nan, math.nan, math.nan, n, 0
    d = np.linspace(0.1 * h, 0.9 * h, 200)
    rows = []
    for z, p in ps:
        o = np.argsort(h - z)
        rows.append(np.interp(d, (h - z)[o], p[o], left=np.nan, right=np.nan))
    a = np.array(rows)
    whole = np.nanmean(a, axis=0)
    whole_half = np.nanmean(0.5 * (np.nanquantile(a, 0.95, axis=0) - np.nanquantile(a, 0.05, axis=0)))
    errs, halves = [], []
    subsets = list(itertools.combinations(range(n), k))
    for s in subsets:
        sub = a[list(s)]
        errs.append(np.sqrt(np.nanmean((np.nanmean(sub, axis=0) - whole) ** 2)))
        halves.append(np.nanmean(0.5 * (np.nanquantile(sub, 0.95, axis=0) - np.nanquantile(sub, 0.05, axis=0))))
    scale = float(np.nanmean(np.abs(whole)))
    return (float(np.sqrt(np.mean(np.square(errs)))) / scale, float(np.mean(halves)), float(whole_half), n,
            len(subsets))


def command_sets(folder, stage):
    """The --set arguments of a stage's command (its provenance), in order."""
    words = str(provenance(folder, stage).get("command", "")).split()
    return [words[i + 1] for i, w in enumerate(words[:-1]) if w == "--set"]


def rerun_fem_fill(silo, full, quick, out, which):
    """Re-run the full profile's FEM filling with one of the quick profile's choices:
    which = "numerics": the quick profile's fem.* settings (mesh, layers), the full run's material
    and fill height; which = "material": the quick run's calibrated material, the full run's
    mesh, layers and height. Returns (result path, wall seconds)."""
    import shlex
    import subprocess
    import time
    scene = os.path.join(full, "scenes", "fem_fill.toml")
    full_sets, quick_sets = command_sets(full, "fem_fill"), command_sets(quick, "fem_fill")
    keep = lambda sets, pred: [s for s in sets if pred(s.split("=", 1)[0])]
    is_numerics = lambda k: k.startswith("fem.") and k != "fem.material_file"
    if which == "numerics":
        sets = keep(full_sets, lambda k: not is_numerics(k)) + keep(quick_sets, is_numerics)
    else:
        sets = keep(full_sets, lambda k: k != "fem.material_file") + keep(quick_sets, lambda k: k == "fem.material_file")
    path = os.path.join(out, f"fem_fill_{which}.h5")
    cmd = [silo, "run", scene, "-o", path, "--threads", "2", "--no-plot"] + sum((["--set", s] for s in sets), [])
    t0 = time.monotonic()
    with open(path + ".log", "w") as log:
        log.write(" ".join(shlex.quote(c) for c in cmd) + "\n")
        log.flush()
        subprocess.run(cmd, check=True, stdout=log, stderr=subprocess.STDOUT)
    return path, time.monotonic() - t0


def folder_name(folder):
    return os.path.basename(os.path.normpath(folder))


def verdicts(folder):
    out = {}
    path = os.path.join(folder, "consistency.h5")
    if not os.path.exists(path):
        return out
    with h5py.File(path, "r") as f:
        for name in f["/consistency"]:
            g = f["/consistency"][name]
            v = g.attrs.get("verdict", b"")
            out[name] = v.decode() if isinstance(v, bytes) else str(v)
    return out


def fmt(v):
    return "" if not (isinstance(v, (int, float)) and math.isfinite(v)) else f"{v:.4g}"


def whole_profile_rows(fq, ff, hq, hf, head):
    """Rows (quantity, quick, full, quick - full, unit, note) of the two profiles' answers."""
    rows = []
    for name, label, unit in (("material_phi_i", "calibrated phi_i", "deg"),
                              ("material_phi_w", "calibrated phi_w", "deg"),
                              ("material_phi_r", "calibrated phi_r", "deg"),
                              ("material_poisson", "calibrated Poisson's ratio (from K_fill)", ""),
                              ("material_density", "calibrated bulk density", "kg/m^3")):
        q, f = scalar(fq["calibration"], f"/scalars/{name}"), scalar(ff["calibration"], f"/scalars/{name}")
        scale = 180 / math.pi if unit == "deg" and abs(f) < 2 else 1.0
        rows.append((label, q * scale, f * scale, (q - f) * scale, unit, "-"))
        if name == "material_phi_i":
            head["phi_i_difference_deg"] = (q - f) * scale
    rows.append(("DEM fill height (mean top surface)", hq, hf, hq - hf, "m", "-"))
    for name, label in (("janssen_k", "DEM fill: Janssen k"), ("janssen_mu", "DEM fill: Janssen mu")):
        (q, qse, _), (f, fse, _) = ensemble_mean(fq["dem_fill"], name), ensemble_mean(ff["dem_fill"], name)
        rows.append((label, q, f, q - f, "", f"se {qse:.3g} / {fse:.3g}"))
    (q, qse, nq), (f, fse, nf) = (ensemble_mean(fq["dem_discharge"], "flow_rate_mass"),
                                  ensemble_mean(ff["dem_discharge"], "flow_rate_mass"))
    head["flow_rate_relative"] = (q - f) / f
    head["flow_rate_se_relative"] = math.hypot(qse, fse) / f
    rows.append(("DEM flow rate (steady fit, 10-60 % of the mass that left)", q, f, q - f, "kg/s/m",
                 f"se {qse:.3g} / {fse:.3g} ({nq} / {nf} members)"))
    # A jammed member's rate is that of the flow before the arch formed: the rate compares
    # like with like only where both ensembles flowed (dem/include/silo/dem/discharge.hpp).
    (q, _, _), (f, _, _) = ensemble_mean(fq["dem_discharge"], "jammed"), ensemble_mean(ff["dem_discharge"], "jammed")
    rows.append(("DEM members whose outlet jammed", q, f, q - f, "fraction", "-"))
    head["jammed_fraction_quick"], head["jammed_fraction_full"] = q, f
    (q, _, _), (f, _, _) = (ensemble_mean(fq["dem_discharge"], "discharge_end_time"),
                            ensemble_mean(ff["dem_discharge"], "discharge_end_time"))
    rows.append(("DEM discharge end time (mean)", q, f, q - f, "s", "-"))
    for label, stage, group, key, band in (
            ("DEM filled wall pressure (mean of both walls, cg)", "dem_fill", "/profiles/filled/dem_mean_cg",
             "dem_filled_rms_relative", True),
            ("DEM wall pressure at t = 1 s", "dem_discharge", "/profiles/t_1/dem_mean_cg", "dem_t1_rms_relative", True),
            ("FEM filled wall pressure", "fem_fill", "/profiles/filled/fem_right", "fem_filled_rms_relative", False),
            ("FEM discharge wall pressure", "fem_discharge", "/profiles/discharge/fem_right",
             "fem_discharge_rms_relative", False)):
        pq, pf = profile(fq[stage], group), profile(ff[stage], group)
        rms, rel, half = depth_rms(pq, pf, hq, hf, pf if band else None)
        note = f"{100 * rel:.1f} % of full's mean" + (f"; full band half-width {half / 1e3:.3g} kPa" if band else "")
        rows.append((label, math.nan, math.nan, rms / 1e3, "kPa RMS", note))
        head[key] = rel
    return rows


def single_knob_rows(a, ff, hf, head):
    """Rows (approximation, error, cost note) of the quick profile's choices taken one at a time."""
    rows = []
    k = 5
    rel, half_k, half_all, n, count = member_subsets(ff["dem_fill"], "/profiles/filled/dem_mean_cg", k, hf)
    rows.append((f"{k} DEM members instead of {n} (filled wall pressure; every {k}-subset of the full ensemble)",
                 f"mean of {k} off the mean of {n} by {100 * rel:.2f} % RMS ({count} subsets); "
                 f"band half-width {half_k / 1e3:.3g} kPa against {half_all / 1e3:.3g}",
                 f"{k}/{n} of the members' CPU"))
    head["members_rms_relative"] = rel
    if a.silo:
        full_fill = profile(ff["fem_fill"], "/profiles/filled/fem_right")
        t_full = stage_time(a.full, "fem_fill")
        for which, label in (("numerics", "FEM filling on the quick mesh and layers (full material and height)"),
                             ("material", "FEM filling with the quick calibration's material (full mesh, layers, height)")):
            path, seconds = rerun_fem_fill(a.silo, a.full, a.quick, a.work, which)
            with h5py.File(path, "r") as f:
                var = profile(f, "/profiles/filled/fem_right")
            rms, rel, _ = depth_rms(var, full_fill, hf, hf)
            rows.append((label, f"{100 * rel:.2f} % RMS of the full FEM filling ({rms / 1e3:.3g} kPa)",
                         f"{seconds:.3g} s against the full run's {t_full:.3g} s"))
            head[f"fem_fill_{which}_rms_relative"] = rel
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("quick", help="result folder of the quick profile")
    ap.add_argument("full", help="result folder of the full profile")
    ap.add_argument("-o", "--output", help="Markdown file to append to (default: stdout)")
    ap.add_argument("--toml", help="write the headline figures to this TOML file")
    ap.add_argument("--silo", help="silo binary: also re-run the FEM filling with one quick choice at a time")
    ap.add_argument("--work", default=".", help="folder of those re-runs (default: .)")
    ap.add_argument("--full-cost", action="append", default=[], metavar="STAGE=SECONDS:WHERE",
                    help="the full run's cost of a stage that took its work from a cache (e.g. the calibration's "
                         "DEM lab points), measured elsewhere; WHERE says by which run (repeatable)")
    a = ap.parse_args()

    head = {}
    names = ("calibration", "dem_fill", "dem_discharge", "fem_fill", "fem_discharge")
    fq = {s: h5py.File(os.path.join(a.quick, f"{s}.h5"), "r") for s in names}
    ff = {s: h5py.File(os.path.join(a.full, f"{s}.h5"), "r") for s in names}
    hq = ensemble_mean(fq["dem_fill"], "surface_height_mean")[0]
    hf = ensemble_mean(ff["dem_fill"], "surface_height_mean")[0]
    rows = whole_profile_rows(fq, ff, hq, hf, head)
    knobs = single_knob_rows(a, ff, hf, head)

    stages = ("calibration", "dem_fill", "dem_discharge", "analytic", "fem_fill", "fem_discharge")
    tq = {s: stage_time(a.quick, s) for s in stages}
    tf = {s: stage_time(a.full, s) for s in stages}
    cost_notes = []
    for spec in a.full_cost:
        stage, rest = spec.split("=", 1)
        seconds, where = rest.split(":", 1)
        cost_notes.append(f"full {stage}: {tf[stage]:.3g} s in this run (its work from the cache), "
                          f"{float(seconds):.4g} s from scratch ({where}), which the totals use")
        tf[stage] = float(seconds)
    total_q = sum(v for v in tq.values() if math.isfinite(v))
    total_f = sum(v for v in tf.values() if math.isfinite(v))
    head["time_ratio"] = total_f / total_q
    vq, vf = verdicts(a.quick), verdicts(a.full)

    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%MZ")
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    lines = [f"## Quick against full ({now}; load average at the end {load})", "",
             # The folders by name only: a result file names no path of the machine it ran on.
             f"Quick: `{folder_name(a.quick)}/` (commit {commit_of(a.quick)}); full: `{folder_name(a.full)}/` "
             f"(commit {commit_of(a.full)}).", "",
             "### The two profiles' answers", "",
             "| quantity | quick | full | quick - full | unit | note |", "|---|---|---|---|---|---|"]
    lines += [f"| {label} | {fmt(q)} | {fmt(f)} | {fmt(d)} | {unit} | {note} |" for label, q, f, d, unit, note in rows]
    lines += ["", "### One approximation at a time", "", "| approximation | error | cost |", "|---|---|---|"]
    lines += [f"| {label} | {err} | {cost} |" for label, err, cost in knobs]
    lines += ["", "### Cost", "", "| stage | quick wall s | full wall s |", "|---|---|---|"]
    lines += [f"| {s} | {fmt(tq[s])} | {fmt(tf[s])} |" for s in stages]
    lines += [f"| total | {fmt(total_q)} | {fmt(total_f)} (x{head['time_ratio']:.3g}) |", ""]
    lines += [f"- {n}" for n in cost_notes] + ([""] if cost_notes else [])
    lines += [
              "| consistency check | quick verdict | full verdict |", "|---|---|---|"]
    lines += [f"| {k} | {vq.get(k, '-')} | {vf.get(k, '-')} |" for k in sorted(set(vq) | set(vf))]
    text = "\n".join(lines) + "\n\n"
    if a.output:
        with open(a.output, "a") as out:
            out.write(text)
    else:
        sys.stdout.write(text)
    if a.toml:
        # The table the report quotes (workflows/src/profile_accuracy.cpp lists the keys it accepts).
        head["filled_verdict_agrees"] = 1.0 if vq.get("filled") == vf.get("filled") else 0.0
        head["quick_wall_s"], head["full_wall_s"] = total_q, total_f
        tmp = a.toml + ".partial"
        with open(tmp, "w") as out:
            out.write("# The quick profile's answers against the full profile's, written by bench/profile_trade.py\n"
                      "# (bench/profile_trade_results.md has the whole table). Re-measure after a model changes.\n")
            out.write("[profile_accuracy]\n")
            out.write(f'name = "measured {now} by bench/profile_trade.sh; quick commit {commit_of(a.quick)[:12]}, '
                      f'full commit {commit_of(a.full)[:12]}"\n')
            for key, v in head.items():
                if math.isfinite(v):
                    out.write(f"{key} = {v:.6g}\n")
        os.replace(tmp, a.toml)

if __name__ == "__main__":
    main()
