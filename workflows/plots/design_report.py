"""Figures and design.html of `silo design` from its design.h5 (workflows/src/design_output.hpp).

Draws what the file holds; every number (maxima, ratios, standard errors, shares, the Jenike
limit) comes from the C++ side. Usage: design_report.py DESIGN.h5 OUT_DIR
"""
import html
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

STATES = ("filled", "discharge")
ZONES = ("wall", "transition", "hopper")
STATE_TEXT = {"filled": "filling", "discharge": "discharge"}
ZONE_TEXT = {"wall": "vertical wall", "transition": "transition", "hopper": "hopper"}
PARAM_TEXT = {"phi_i": "phi_i", "phi_w": "phi_w", "k": "K", "janbu_number": "Janbu N"}


def text_lines(f, path):
    if path not in f:
        return []
    raw = f[path][()]
    raw = raw.decode() if isinstance(raw, bytes) else str(raw)
    return raw.split("\n")[:-1] if raw.endswith("\n") else raw.split("\n")


def column(f, name):
    return np.asarray(f["/cases/" + name][()]) if "/cases/" + name in f else None


def optional_column(f, name):
    """A column that older design files do not have: zeros then (a centred outlet)."""
    path = "/cases/" + name
    return f[path][()] if path in f else np.zeros(len(f["/cases/case"][()]))


def outlet_text(b, e):
    """B and, when off-centre, the outlet's centre e_o/d_c (design.outlet_eccentricities)."""
    return "B = %g m" % b if e == 0 else "B = %g m at e_o = %g d_c" % (b, e)


def bottom_text(beta):
    return "flat bottom" if beta == 0 else "hopper %g deg" % beta


def draw_envelopes(f, out, discharge):
    """One figure per (width, outlet, its position): rows slenderness, columns bottoms; p/(gamma R)
    against z/h. An eccentric case's full model has two walls: the right one (the outlet's side)
    in full lines, the left one dash-dotted."""
    width, outlet = column(f, "width_m"), column(f, "outlet_width_m")
    ecc = optional_column(f, "outlet_eccentricity_eo_over_dc")
    slender, beta = column(f, "slenderness_hc_over_dc"), column(f, "hopper_half_angle_deg")
    hopper_h, fill_h = column(f, "hopper_height_m"), column(f, "fill_height_m")
    files = []
    for w, b, e in sorted(set(zip(width, outlet, ecc))):
        pick = np.where((width == w) & (outlet == b) & (ecc == e))[0]
        rows, cols = list(np.unique(slender[pick])), list(np.unique(beta[pick]))
        # 2.9 inches a row of axes, and room below for the legend and above for the title.
        height = 2.9 * len(rows) + 1.5
        fig, axes = plt.subplots(len(rows), len(cols), figsize=(max(7.5, 3.6 * len(cols)), height),
                                 squeeze=False, sharey=True)
        for i in pick:
            ax = axes[rows.index(slender[i])][cols.index(beta[i])]
            g = "/cases/case_%03d" % i
            wall = ", right wall" if e > 0 else ""
            style = [("filled", "fem", "C0", "-", "FEM filling" + wall), ("filled", "en", "C0", "--", "EN filling"),
                     ("discharge", "fem", "C3", "-", "FEM discharge" + wall),
                     ("discharge", "en", "C3", "--", "EN discharge")]
            if e > 0:
                style += [("filled", "fem_left", "C0", "-.", "FEM filling, left wall"),
                          ("discharge", "fem_left", "C3", "-.", "FEM discharge, left wall")]
            scale = 0.0  # the x range: EN, the FEM's window means and its band, not a corner's peak
            for state, src, colour, ls, label in style:
                if state == "discharge" and not discharge:
                    continue
                path = "%s/%s/%s" % (g, state, src)
                if path + "/z_over_h" not in f:
                    continue
                zh, ph = f[path + "/z_over_h"][()], f[path + "/p_over_gamma_r"][()]
                se = f[path + "/p_over_gamma_r_se"][()]
                win = "%s/%s/%s_windows" % (g, state, src)
                if src.startswith("fem") and win + "/p_over_gamma_r" in f:
                    ax.plot(ph, zh, color=colour, ls=ls, lw=0.6, alpha=0.6)
                    z0, z1 = f[win + "/z0_over_h"][()], f[win + "/z1_over_h"][()]
                    pw = f[win + "/p_over_gamma_r"][()]
                    for k in range(len(pw)):
                        ax.plot([pw[k], pw[k]], [z0[k], z1[k]], color=colour, lw=2.2 if src == "fem" else 1.4,
                                ls=ls, label=label + " (window means)" if k == 0 else None)
                    scale = max(scale, float(np.max(pw)))
                else:
                    ax.plot(ph, zh, color=colour, ls=ls, lw=1.4, label=label)
                    scale = max(scale, float(np.nanmax(ph)))
                if src == "fem" and np.all(np.isfinite(se)):
                    ax.fill_betweenx(zh, ph - se, ph + se, color=colour, alpha=0.2, lw=0,
                                     label="FEM +-1 se (calibration)" if state == "filled" else None)
            if beta[i] > 0:
                ax.axhline(hopper_h[i] / fill_h[i], color="0.5", lw=0.7, ls=":")
            if discharge and "%s/discharge/fem/z_over_h" % g not in f:
                # Say why the red curves are missing, so that no reader takes a failed run for a
                # silo without discharge loads (design.csv names the failed run).
                ax.text(0.97, 0.03, "FEM discharge failed", transform=ax.transAxes, ha="right", va="bottom",
                        fontsize=8, color="C3")
            ax.set_title("h_c/d_c = %g, %s" % (slender[i], bottom_text(beta[i])), fontsize=9)
            ax.grid(alpha=0.3)
            ax.set_xlim(0, 1.25 * scale if scale > 0 else None)
        for r in range(len(rows)):
            axes[r][0].set_ylabel("height z / h [-]")
        for c in range(len(cols)):
            axes[-1][c].set_xlabel("wall normal pressure p / (gamma R) [-]")
        handles, labels = axes[-1][-1].get_legend_handles_labels()
        ncol = 2 if len(cols) < 3 else 3
        fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize=8, frameon=False)
        # Three short lines, so that the title fits the figure's width.
        where = "centred" if e == 0 else "centre e_o = %g m right of the axis" % (e * w)
        fig.suptitle("Wall pressure envelopes, d_c = %g m, outlet B = %g m, %s\n"
                     "R: hydraulic radius (d_c/2 between two walls, d_c/4 in a circle); h: equivalent surface "
                     "above the outlet; dotted: transition\n"
                     "thin FEM lines: pointwise pressures (a corner's peak runs off the scale); thick: means over "
                     "windows of pi d_c/16 (EN 5.2.1.2)" % (w, b, where),
                     fontsize=8, y=0.998)
        legend_rows = -(-len(labels) // ncol)
        fig.tight_layout(rect=(0, (0.1 + 0.17 * legend_rows) / height, 1, 1 - 0.55 / height))
        name = "envelopes_dc%g_B%g.png" % (w, b) if e == 0 else "envelopes_dc%g_B%g_e%g.png" % (w, b, e)
        fig.savefig(os.path.join(out, name), dpi=110)
        plt.close(fig)
        files.append(name)
    return files


def draw_ratio_slenderness(f, out, states):
    slender, beta, outlet = column(f, "slenderness_hc_over_dc"), column(f, "hopper_half_angle_deg"), column(
        f, "outlet_width_m")
    ecc = optional_column(f, "outlet_eccentricity_eo_over_dc")
    outlets = sorted(set(zip(outlet, ecc)))
    fig, axes = plt.subplots(1, len(states), figsize=(5.5 * len(states), 4.2), squeeze=False)
    for k, state in enumerate(states):
        ax = axes[0][k]
        r = column(f, "ratio_fem_en_%s_wall" % state)
        se = column(f, "ratio_fem_en_%s_wall_se" % state)
        for j, b in enumerate(np.unique(beta)):
            for m, (o, e) in enumerate(outlets):
                pick = np.where((beta == b) & (outlet == o) & (ecc == e))[0]
                pick = pick[np.argsort(slender[pick])]
                ax.errorbar(slender[pick], r[pick], yerr=np.nan_to_num(se[pick]), color="C%d" % j,
                            ls=["-", "--", ":"][m % 3], marker="os^"[m % 3], ms=4, capsize=2,
                            label="%s, %s" % (bottom_text(b), outlet_text(o, e)))
        ax.axhline(1.0, color="k", lw=0.8)
        ax.set_xlabel("slenderness h_c / d_c [-]")
        ax.set_ylabel("FEM / EN maximum on the vertical wall [-]")
        ax.set_title("%s: above 1, EN is on the unsafe side" % STATE_TEXT[state], fontsize=10)
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "ratio_slenderness.png"), dpi=110)
    plt.close(fig)
    return "ratio_slenderness.png"


def draw_ratio_angle(f, out, states):
    slender, beta = column(f, "slenderness_hc_over_dc"), column(f, "hopper_half_angle_deg")
    outlet = column(f, "outlet_width_m")
    ecc = optional_column(f, "outlet_eccentricity_eo_over_dc")
    outlets = sorted(set(zip(outlet, ecc)))
    hop = beta > 0
    if not np.any(hop):
        return None
    fig, axes = plt.subplots(len(states), 2, figsize=(10, 3.8 * len(states)), squeeze=False)
    for k, state in enumerate(states):
        for c, zone in enumerate(("transition", "hopper")):
            ax = axes[k][c]
            r = column(f, "ratio_fem_en_%s_%s" % (state, zone))
            se = column(f, "ratio_fem_en_%s_%s_se" % (state, zone))
            for j, s in enumerate(np.unique(slender)):
                for m, (o, e) in enumerate(outlets):
                    pick = np.where(hop & (slender == s) & (outlet == o) & (ecc == e))[0]
                    pick = pick[np.argsort(beta[pick])]
                    ax.errorbar(beta[pick], r[pick], yerr=np.nan_to_num(se[pick]), color="C%d" % j,
                                ls=["-", "--", ":"][m % 3], marker="os^"[m % 3], ms=4, capsize=2,
                                label="h_c/d_c = %g, %s" % (s, outlet_text(o, e)))
            ax.axhline(1.0, color="k", lw=0.8)
            ax.set_xlabel("hopper half-angle beta [deg]")
            ax.set_ylabel("FEM / EN maximum [-]")
            ax.set_title("%s, %s zone" % (STATE_TEXT[state], ZONE_TEXT[zone]), fontsize=10)
            ax.grid(alpha=0.3)
    axes[0][1].legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "ratio_hopper_angle.png"), dpi=110)
    plt.close(fig)
    return "ratio_hopper_angle.png"


def draw_flow_map(f, out):
    phi_w, limit = f["/flow_map/phi_w_deg"][()], f["/flow_map/jenike_limit_deg"][()]
    phi_i, phi_w0 = f["/flow_map"].attrs["phi_i_deg"], f["/flow_map"].attrs["phi_w_deg"]
    var = f["/flow_map/variant_phi_w_deg"][()]
    beta = column(f, "hopper_half_angle_deg")
    ecc = optional_column(f, "outlet_eccentricity_eo_over_dc")
    fem = text_lines(f, "/cases/flow_pattern_fem")
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    flow = f["/flow_map"].attrs["flow"] if "flow" in f["/flow_map"].attrs else "plane"
    flow = flow.decode() if isinstance(flow, bytes) else str(flow)
    ax.fill_betweenx(phi_w, 0, limit, color="C2", alpha=0.15, label="mass flow (Jenike, %s flow)" % flow)
    ax.plot(limit, phi_w, color="C2", lw=1.5, label="Jenike %s-flow limit, phi_i = %.1f deg" % (flow, phi_i))
    lo, hi = float(np.min(var)), float(np.max(var))
    if hi > lo:
        ax.axhspan(lo, hi, color="0.6", alpha=0.25, label="phi_w +-1 se")
    centred = ecc == 0
    for n, b in enumerate(np.unique(beta[(beta > 0) & centred])):
        idx = [i for i in range(len(beta)) if beta[i] == b and centred[i]]
        mass = sum(1 for i in idx if fem[i] == "mass")
        known = sum(1 for i in idx if fem[i])
        label = "FEM: mass flow in %d of %d cases" % (mass, known) if known else "FEM: no discharge"
        filled = known > 0 and mass == known
        ax.plot([b], [phi_w0], marker="o", ms=9, color="C0", mfc="C0" if filled else "white", ls="none")
        ax.annotate("%g deg: %s" % (b, label), (b, phi_w0), textcoords="offset points",
                    xytext=(6, 10 if n % 2 == 0 else -18), fontsize=8)
    # An eccentric case's asymmetric hopper at its two walls' half-angles joined by a bar: Jenike's
    # mass flow needs both inside the limit (design_loads.hpp's predicted_flow_pattern).
    if "/cases/hopper_left_half_angle_deg" in f:
        left, right = column(f, "hopper_left_half_angle_deg"), column(f, "hopper_right_half_angle_deg")
        first = True
        for i in np.where((beta > 0) & ~centred)[0]:
            y = phi_w0 - 2.5
            mass = fem[i] == "mass"
            ax.plot([right[i], left[i]], [y, y], color="C1", lw=1.2, marker="s", ms=5,
                    mfc="C1" if mass else "white", label="eccentric hopper: its two walls (FEM mass flow filled)"
                    if first else None)
            first = False
    ax.set_xlim(0, 90)
    ax.set_ylim(0, float(np.max(phi_w)))
    ax.set_xlabel("hopper half-angle beta [deg]")
    ax.set_ylabel("wall friction angle phi_w [deg]")
    ax.set_title("Flow pattern over the sweep (filled marker: the FEM discharge is in mass flow in every\n"
                 "centred case of that half-angle; flat bottoms, beta = 90 deg, are funnel flow)", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "flow_map.png"), dpi=110)
    plt.close(fig)
    return "flow_map.png"


def draw_shares(f, out, states):
    params = text_lines(f, "/uncertainty/parameters")
    if not params or "/uncertainty/mean_share" not in f:
        return None
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for ax, src in zip(axes, ("fem", "en")):
        tags = ["%s_%s_%s" % (src, s, z) for s in states for z in ZONES]
        tags = [t for t in tags if "/uncertainty/mean_share/" + t in f]
        bottom = np.zeros(len(tags))
        for k, p in enumerate(params):
            v = np.array([f["/uncertainty/mean_share/" + t][()][k] for t in tags])
            v = np.nan_to_num(v)
            ax.bar(range(len(tags)), v, bottom=bottom, color="C%d" % k, label=PARAM_TEXT.get(p, p))
            bottom += v
        ax.set_xticks(range(len(tags)))
        ax.set_xticklabels(["%s\n%s" % (STATE_TEXT[t.split("_")[1]], ZONE_TEXT[t.split("_")[2]]) for t in tags],
                           fontsize=7)
        ax.set_ylabel("share of the variance of the zone maximum [-]")
        ax.set_title("%s: mean share of each parameter over the cases" % ("FEM" if src == "fem" else "EN 1991-4"),
                     fontsize=10)
        ax.set_ylim(0, 1.05)
        ax.grid(alpha=0.3, axis="y")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "uncertainty_shares.png"), dpi=110)
    plt.close(fig)
    return "uncertainty_shares.png"


def cell(r, se):
    if not np.isfinite(r):
        return "<td class='na'>-</td>"
    cls = "unsafe" if r > 1.0 else ""
    if np.isfinite(se) and se > 0:
        cls += " sure" if r - se > 1.0 else ""
        text = "%.2f &plusmn; %.2f" % (r, se)
    else:
        text = "%.2f" % r
    return "<td class='%s'>%s</td>" % (cls.strip(), text)


def write_html(f, out, figures, states):
    labels = text_lines(f, "/cases/label")
    en_class = text_lines(f, "/cases/en_slenderness_class")
    jen = text_lines(f, "/cases/flow_pattern_jenike")
    fem = text_lines(f, "/cases/flow_pattern_fem")
    notes = text_lines(f, "/cases/note")
    exceeds = column(f, "fem_exceeds_en")
    ecc, offset = optional_column(f, "outlet_eccentricity_eo_over_dc"), optional_column(f, "outlet_offset_m")
    large = optional_column(f, "en_large_eccentricity")
    d = f["/design"].attrs
    prov = f["/provenance"].attrs

    def attr(a, k):
        v = a[k] if k in a else ""
        return v.decode() if isinstance(v, bytes) else str(v)

    rows = []
    for i, lab in enumerate(labels):
        cells = ""
        for s in states:
            for z in ZONES:
                c = cell(column(f, "ratio_fem_en_%s_%s" % (s, z))[i], column(f, "ratio_fem_en_%s_%s_se" % (s, z))[i])
                if s == "discharge" and large[i] == 1 and "'na'" not in c:  # EN 5.2.4 not covered
                    c = c.replace("</td>", " &dagger;</td>")
                cells += c
        mark = " class='exceeds'" if exceeds[i] == 1 else ""
        where = "centred" if ecc[i] == 0 else "e<sub>o</sub> = %g m (%g d<sub>c</sub>)%s" % (
            offset[i], ecc[i], " &dagger;" if large[i] == 1 else "")
        rows.append("<tr%s><td>%d</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td>%s<td>%s</td></tr>" % (
            mark, i, html.escape(lab), where, html.escape(en_class[i]), jen[i], fem[i] or "-", cells,
            html.escape(notes[i])))
    head = "".join("<th>%s<br>%s</th>" % (STATE_TEXT[s], ZONE_TEXT[z]) for s in states for z in ZONES)
    n_exceed = int(np.sum(exceeds == 1))
    body = """<!DOCTYPE html><html><head><meta charset="utf-8"><title>silo design %(name)s</title>
<style>body{font-family:sans-serif;margin:1.5em;max-width:1400px} table{border-collapse:collapse;font-size:12px}
td,th{border:1px solid #bbb;padding:2px 6px;text-align:right} td:nth-child(2),td:nth-child(3){text-align:left;white-space:nowrap}
td:last-child{text-align:left;font-size:11px;max-width:28em;color:#555} td:nth-child(n+7):not(:last-child){white-space:nowrap} th{text-align:center}
tr.exceeds td:first-child{background:#f4c7c3} td.unsafe{background:#f9d6d2} td.unsafe.sure{background:#e8867b;font-weight:bold}
td.na{color:#999} img{max-width:100%%;border:1px solid #ddd;margin:0.5em 0}</style></head><body>
<h1>Design study %(name)s</h1>
<p>Material <code>%(material)s</code> (%(mname)s, hash %(mhash)s); base FEM scene <code>%(fem)s</code>
(hash %(fhash)s); mesh %(mesh)s, loading %(loading)s; %(runs)s runs (%(computed)s computed, %(cached)s
from the cache, %(failed)s failed); silo %(version)s, commit %(commit)s, %(started)s.</p>
<p><b>%(nexceed)d of %(ncases)d cases</b> have a zone where the FEM maximum exceeds EN 1991-4's (EN on the
unsafe side): their number is shaded. Each cell is FEM maximum / EN maximum in the zone &plusmn; one standard
error carried from the calibration (one-at-a-time runs at &plusmn;1 se); pink: above 1, red: above 1 by more
than one standard error. Flow pattern: Jenike's plane-flow criterion for the material, and the FEM
discharge's own classification (mass: the solid slides along the whole hopper wall, both walls of an
eccentric case's full model). Outlet: centred, or its centre e<sub>o</sub> from the axis towards the right wall;
an eccentric case's FEM maxima are the worse of its two walls. &dagger;: e<sub>o</sub> &gt; 0.25 d<sub>c</sub> in a
slender silo, where EN 1991-4 5.2.4 prescribes its large-eccentricity discharge loads (a flow channel against the
wall), which are not implemented: the discharge ratios marked compare the FEM with EN's symmetric discharge loads
and do not say whether EN's eccentric procedure is safe. Over an asymmetric hopper no EN hopper load is computed
(EN 1991-4 section 6 is written for a symmetric hopper): its transition and hopper cells are empty.</p>
<table><tr><th>case</th><th>geometry</th><th>outlet</th><th>EN class</th><th>flow (Jenike)</th><th>flow (FEM)</th>%(head)s<th>note</th></tr>
%(rows)s</table>
%(figures)s
</body></html>""" % {
        "name": html.escape(attr(f["/scene"].attrs, "name") if "name" in f["/scene"].attrs else ""),
        "material": html.escape(attr(d, "material_file")), "mname": html.escape(attr(d, "material_name")),
        "mhash": attr(d, "material_hash"), "fem": html.escape(attr(d, "fem_scene")),
        "fhash": attr(d, "fem_scene_hash"), "mesh": attr(d, "mesh"), "loading": attr(d, "loading"),
        "runs": attr(d, "runs"), "computed": attr(d, "runs_computed"), "cached": attr(d, "runs_cached"),
        "failed": attr(d, "runs_failed"), "version": attr(prov, "version"), "commit": attr(prov, "git_commit"),
        "started": attr(prov, "started_utc"), "nexceed": n_exceed, "ncases": len(labels), "head": head,
        "rows": "\n".join(rows),
        "figures": "\n".join("<h2>%s</h2><img src='%s' alt='%s'>" % (t, n, t) for t, n in figures if n)}
    tmp = os.path.join(out, "design.html.partial")
    with open(tmp, "w") as fh:
        fh.write(body)
    os.replace(tmp, os.path.join(out, "design.html"))


def main():
    path, out = sys.argv[1], sys.argv[2]
    with h5py.File(path, "r") as f:
        discharge = int(f["/design"].attrs["discharge"]) == 1
        states = STATES if discharge else ("filled",)
        figures = [("Pressure envelopes", n) for n in draw_envelopes(f, out, discharge)]
        figures.append(("FEM / EN against slenderness", draw_ratio_slenderness(f, out, states)))
        figures.append(("FEM / EN against the hopper half-angle", draw_ratio_angle(f, out, states)))
        figures.append(("Flow pattern", draw_flow_map(f, out)))
        figures.append(("Uncertainty of the calibrated parameters", draw_shares(f, out, states)))
        write_html(f, out, figures, states)


if __name__ == "__main__":
    main()
