"""Validation report of a silo pipeline: one self-contained HTML file (plots embedded as PNG)
plus a short Markdown summary, from the stage result files (HDF5).

Usage: python3 report.py --out DIR [--profile P] [--total-seconds S] [--consistency FILE.h5]
                         [--validation same_material|reproduction] STAGE=RESULT.h5 ...
Sections appear for the stages the pipeline ran; every number comes from a result file.
"""
import argparse
import base64
import html
import io
import math
import os
import sys

os.environ.setdefault("MPLBACKEND", "Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


class Result:
    def __init__(self, stage, path):
        self.stage, self.path = stage, path
        with h5py.File(path, "r") as f:
            if text(f.attrs.get("format", "")) != "silo-result":
                raise SystemExit(f"{path}: not a silo result file")
            self.scene = {k: text(v) for k, v in f["scene"].attrs.items()} if "scene" in f else {}
            self.prov = {k: (text(v) if isinstance(v, (bytes, str)) else float(v))
                         for k, v in f["provenance"].attrs.items()} if "provenance" in f else {}
            self.scalars, self.units = {}, {}
            if "scalars" in f:
                for k, d in f["scalars"].items():
                    self.scalars[k] = float(d[()][0])
                    self.units[k] = text(d.attrs.get("unit", ""))
            self.profiles = {}  # (state, source) -> dict of arrays + label
            if "profiles" in f:
                for state, g in f["profiles"].items():
                    for src, p in g.items():
                        if not isinstance(p, h5py.Group) or "z" not in p or "normal" not in p:
                            continue
                        entry = {k: p[k][()] for k in p.keys() if isinstance(p[k], h5py.Dataset)}
                        entry["label"] = text(p.attrs.get("label", src))
                        self.profiles[(state, src)] = entry
            self.series = {}
            if "series" in f:
                def visit(name, obj):
                    if isinstance(obj, h5py.Group) and "t" in obj:
                        self.series[name] = {k: obj[k][()] for k in obj.keys() if isinstance(obj[k], h5py.Dataset)}
                f["series"].visititems(visit)

    @property
    def wall_time(self):
        return self.prov.get("wall_time_s", self.scalars.get("wall_time_s", float("nan")))


def png(fig):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    plt.close(fig)
    return buf.getvalue()


def profile_figure(results, state, title):
    fig, (ax_n, ax_s) = plt.subplots(1, 2, figsize=(12, 8.5), sharey=True)
    # Twenty distinct colours: the default ten repeat once a report has more curves, and two
    # stages would then share one colour.
    colours = iter(plt.get_cmap("tab20").colors * 3)
    stages = {r.stage for r in results}
    drawn = 0
    for r in results:
        # A discharge result also holds its filled state, the same as its filling stage's.
        if state == "filled" and r.stage.endswith("_discharge") and r.stage.replace("_discharge", "_fill") in stages:
            continue
        for (st, src), p in sorted(r.profiles.items()):
            if st != state:
                continue
            if ("_left" in src or "_right" in src) and any("mean" in s for (t, s) in r.profiles if t == state):
                continue  # the figure shows the mean of both walls; the table lists each wall
            z, pn = p["z"], p["normal"] / 1e3
            thin = src.startswith("en1991_4")
            label = f"{r.stage}: {p['label']}"
            line, = ax_n.plot(pn, z, lw=1.0 if thin else 2.0, ls=":" if thin else "-", label=label, color=next(colours))
            lo, hi = [k for k in ("normal_p05", "normal_p95") if k in p], None
            if len(lo) == 2:
                ax_n.fill_betweenx(z, p["normal_p05"] / 1e3, p["normal_p95"] / 1e3, color=line.get_color(), alpha=0.2,
                                   label=f"{r.stage}: 5-95% band")
            if "shear" in p:
                ax_s.plot(p["shear"] / 1e3, z, lw=1.0 if thin else 2.0, ls=":" if thin else "-", color=line.get_color())
            drawn += 1
    if not drawn:
        plt.close(fig)
        return None
    ax_n.set_xlabel("wall normal pressure (kPa)")
    ax_s.set_xlabel("wall friction traction (kPa)")
    ax_n.set_ylabel("height above the outlet level z (m)")
    for ax in (ax_n, ax_s):
        ax.grid(True, alpha=0.3)
        ax.set_xlim(left=0)
    fig.suptitle(title)
    fig.tight_layout(rect=(0, 0.22, 1, 1))
    fig.legend(*ax_n.get_legend_handles_labels(), loc="lower center", ncol=3, fontsize=7, frameon=False)
    return png(fig)


def series_figure(results):
    items = [(r, name, s) for r in results for name, s in sorted(r.series.items())]
    if not items:
        return None
    fig, axes = plt.subplots(len(items), 1, figsize=(10, 3 * len(items)), squeeze=False)
    for ax, (r, name, s) in zip(axes[:, 0], items):
        t = s["t"]
        for k, v in sorted(s.items()):
            if k == "t" or k.endswith(("_p05", "_p95", "_std")) or len(v) != len(t):
                continue
            line, = ax.plot(t, v, label=k)
            if k + "_p05" in s and k + "_p95" in s:
                ax.fill_between(t, s[k + "_p05"], s[k + "_p95"], color=line.get_color(), alpha=0.2)
        ax.set_title(f"{r.stage}: {name}")
        ax.set_xlabel("t (s)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    return png(fig)


def read_consistency(path):
    """The consistency figures the pipeline computed (consistency.h5, core/consistency.hpp):
    read and drawn here, never computed."""
    out = {"verdict": "", "items": []}
    with h5py.File(path, "r") as f:
        g = f["consistency"]
        out["verdict"] = text(g.attrs.get("verdict", ""))
        for name, c in g.items():
            item = {k: (text(v) if isinstance(v, (bytes, str)) else float(v)) for k, v in c.attrs.items()}
            item["name"] = name
            for k in ("z", "model", "mean", "lower", "upper"):
                item[k] = c[k][()] if k in c else np.array([])
            out["items"].append(item)
    order = ["filled", "discharge_t0p2", "discharge_t1", "discharge_ratio_t0p2", "discharge_ratio_t1"]
    out["items"].sort(key=lambda i: order.index(i["name"]) if i["name"] in order else len(order))
    return out


def consistency_figure(c):
    items = [i for i in c["items"] if len(i["z"])]
    if not items:
        return None
    fig, axes = plt.subplots(1, len(items), figsize=(4.2 * len(items), 6), sharey=True, squeeze=False)
    for ax, i in zip(axes[0], items):
        ratio = i["name"].startswith("discharge_ratio")
        k = 1.0 if ratio else 1e-3
        ax.fill_betweenx(i["z"], i["lower"] * k, i["upper"] * k, color="tab:orange", alpha=0.3, label="DEM: " + i.get("band", ""))
        ax.plot(i["mean"] * k, i["z"], color="tab:orange", label="DEM mean")
        ax.plot(i["model"] * k, i["z"], color="tab:blue", label="FEM")
        ax.set_title(f"{i['name']}: {i.get('verdict', '')}", fontsize=9)
        ax.set_xlabel("discharge / filled pressure (-)" if ratio else "wall normal pressure (kPa)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    axes[0][0].set_ylabel("z (m)")
    fig.tight_layout()
    return png(fig)


def consistency_rows(c):
    rows = []
    for i in c["items"]:
        ratio = i["name"].startswith("discharge_ratio")
        unit = "" if ratio else "kPa"
        k = 1.0 if ratio else 1e-3
        rows.append([i["name"], i.get("what", ""), str(int(i.get("members", 0))), i.get("band", ""),
                     f"{fmt(i.get('z0'))}-{fmt(i.get('z1'))} m", fmt(100 * i.get("fraction_inside", float("nan")), "%"),
                     fmt(i.get("rms", float("nan")) * k, unit), fmt(i.get("mean_half_width", float("nan")) * k, unit),
                     fmt(i.get("rms_over_half_width")), i.get("verdict", ""), i.get("reason", "")])
    return rows


def instant_name(names, t_want=1.0):
    """The group name t_<t> closest to t_want among names like t_0.2, t_1."""
    best = None
    for n in names:
        try:
            t = float(n[2:])
        except ValueError:
            continue
        if best is None or abs(t - t_want) < abs(best[0] - t_want):
            best = (t, n)
    return best


def discharge_figure(results):
    """Speed field of the DEM discharge near t = 1 s with its flow channel, and the flowing
    zone of the FEM discharge with its channel boundary; effective transitions dashed."""
    panels = []
    for r in results:
        with h5py.File(r.path, "r") as f:
            root = f["fields"] if "fields/velocity" in f else (f["members/0/fields"] if "members/0/fields/velocity" in f else None)
            if root is not None and "velocity" in root:
                pick = instant_name(list(root["velocity"].keys()))
                if pick:
                    t, n = pick
                    v = root["velocity"][n]
                    ch = root["flow_channel"][n] if "flow_channel" in root and n in root["flow_channel"] else None
                    panels.append(("dem", r.stage, t, {k: v[k][()] for k in ("x", "z", "speed")},
                                   {k: ch[k][()] for k in ("x_left", "x_right", "z")} if ch is not None else None,
                                   float(ch.attrs.get("transition_height_m", float("nan"))) if ch is not None else float("nan"),
                                   float(v.attrs.get("silo_width_m", float("nan")))))
            elif "fields/flowing" in f and "fields/mesh/nodes" in f:
                nodes = f["fields/mesh/nodes"][()]
                elems = f["fields/mesh/elements"][()].reshape(-1, 4)
                value = f["fields/flow_ratio"][()] if "fields/flow_ratio" in f else f["fields/flowing"][()]
                cb = f["profiles/discharge/channel_boundary"] if "profiles/discharge/channel_boundary" in f else None
                panels.append(("fem", r.stage, None, {"nodes": nodes, "elems": elems, "value": value},
                               {"x": cb["x"][()], "z": cb["z"][()]} if cb is not None else None,
                               r.scalars.get("effective_transition_height", float("nan")), float("nan")))
    if not panels:
        return None
    from matplotlib.collections import PolyCollection
    fig, axes = plt.subplots(1, len(panels), figsize=(5.5 * len(panels), 8), squeeze=False)
    for ax, (kind, stage, t, field, ch, z_eff, width) in zip(axes[0], panels):
        if kind == "dem":
            x, z, sp = field["x"], field["z"], np.ma.masked_invalid(field["speed"])
            m = ax.pcolormesh(x, z, sp, shading="nearest", cmap="viridis")
            fig.colorbar(m, ax=ax, label="mean disc speed (m/s)")
            if ch is not None:
                ok = np.isfinite(ch["x_left"])
                ax.plot(ch["x_left"][ok], ch["z"][ok], "r-", lw=2, label="flow-channel boundary")
                ax.plot(ch["x_right"][ok], ch["z"][ok], "r-", lw=2)
            ax.set_title(f"{stage}: DEM speed at t = {t:g} s")
        else:
            polys = field["nodes"][field["elems"]]
            # The outlet cells move several times the mean: clip so that the channel stays visible.
            pc = PolyCollection(polys, array=np.asarray(field["value"], dtype=float), cmap="viridis", edgecolors="face",
                                linewidths=0.2, clim=(0.0, 2.0))
            ax.add_collection(pc)
            ax.autoscale_view()
            fig.colorbar(pc, ax=ax, label="downward speed / continuity mean speed (clipped at 2)")
            if ch is not None and len(ch["x"]):
                ax.plot(ch["x"], ch["z"], "r-", lw=2, label="flow-channel boundary")
            ax.set_title(f"{stage}: FEM at flow initiation (half model)")
        if np.isfinite(z_eff):
            ax.axhline(z_eff, color="w", ls="--", lw=1.5, label=f"effective transition {z_eff:.2f} m")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("z (m)")
        ax.set_aspect("equal", adjustable="box")
        ax.legend(fontsize=7, loc="lower right", framealpha=0.9)
    fig.tight_layout()
    return png(fig)


def discharge_rows(results):
    """Flow rate, effective transition and pressure change at t = 1 s (DEM: ensemble mean with
    its 5-95% band), the FEM's flow-initiation figures, and how each discharge ended."""
    rows = []

    def val(r, k, unit=""):
        if k not in r.scalars:
            return None
        v = fmt(r.scalars[k], unit)
        if k + "_p05" in r.scalars and k + "_p95" in r.scalars:
            v += f" (5-95%: {fmt(r.scalars[k + '_p05'])} to {fmt(r.scalars[k + '_p95'])})"
        return v

    for r in results:
        if "flow_rate_mass" in r.scalars:
            for label, k, unit in (("flow rate at t = 1 s", "flow_rate_mass_t1", "kg/s/m"),
                                   ("steady flow rate", "flow_rate_mass", "kg/s/m"),
                                   ("effective transition at t = 1 s", "transition_height_t1", "m"),
                                   ("mean wall pressure change at t = 1 s", "mean_pressure_change_t1", "Pa"),
                                   ("p_discharge / p_filled at t = 1 s", "pressure_ratio_t1", ""),
                                   ("flowing fraction at t = 1 s", "flowing_fraction_t1", ""),
                                   ("jammed (1 = an arch stopped the flow)", "jammed", ""),
                                   ("drained (1 = emptied)", "drained", "")):
                v = val(r, k, unit)
                if v is not None:
                    rows.append((r.stage, label, v))
        if "gate_reaction_filled" in r.scalars:
            for label, k, unit in (("outlet reaction, filled", "gate_reaction_filled", "N/m"),
                                   ("outlet reaction, residual", "gate_reaction_residual", "N/m"),
                                   ("flow initiated", "flow_initiated", ""),
                                   ("effective transition", "effective_transition_height", "m"),
                                   ("mass flow (1) or funnel flow (0)", "mass_flow", ""),
                                   ("largest wall pressure rise (pointwise, mesh-dependent)", "discharge_pressure_change_max", "Pa"),
                                   ("at z", "discharge_pressure_change_max_z", "m"),
                                   ("largest window-mean wall pressure rise", "discharge_window_pressure_change_max", "Pa"),
                                   ("its window from z", "discharge_window_pressure_change_z0", "m"),
                                   ("to z", "discharge_window_pressure_change_z1", "m"),
                                   ("window length", "pressure_window", "m"),
                                   ("transition, hopper-side window mean", "transition_window_hopper_discharge", "Pa"),
                                   ("outlet window mean", "outlet_window_pressure_discharge", "Pa")):
                v = val(r, k, unit)
                if v is not None:
                    rows.append((r.stage, label, v))
    return rows


def calibration_rows(results):
    """Targets against the reached values (mean and standard deviation over seeds) for an
    inverse calibration; the measured macro parameters for a forward one."""
    import tomllib
    r = next((r for r in results if r.stage == "calibration"), None)
    if r is None:
        return None
    with h5py.File(r.path, "r") as f:
        attrs = {k: text(v) for k, v in f["calibration"].attrs.items()} if "calibration" in f else {}
        # Keys the lab did not measure (written at their defaults, calibration_run.cpp).
        not_measured = set()
        if "material" in f and "not_measured" in f["material"].attrs:
            not_measured = {k for k in text(f["material"].attrs["not_measured"]).split(",") if k}
        # /scene/effective: the scene resolved with its defaults (README.md, "Result files").
        effective = text(f["scene/effective"][()]) if "scene/effective" in f else ""
    try:
        cfg = tomllib.loads(effective) if effective else {}
    except tomllib.TOMLDecodeError:
        cfg = {}
    targets = cfg.get("targets", {})
    rows = []
    for name in ("phi_i", "phi_w", "phi_r", "k0"):
        if "point_" + name not in r.scalars and "material_" + name not in r.scalars:
            continue
        got = r.scalars.get("point_" + name, r.scalars.get("material_" + name))
        sd = r.scalars.get("point_" + name + "_sd")
        # The mean the verdict judged (a sequential confirmation adds seeds beyond the point's own
        # run of the full lab); its sd is then not the point's.
        if "target_" + name + "_mean" in r.scalars:
            got = r.scalars["target_" + name + "_mean"]
            seeds = r.scalars.get("target_" + name + "_seeds", 0)
            se_t = r.scalars.get("target_" + name + "_se")
            if se_t is not None and seeds > 1:
                sd = se_t * math.sqrt(seeds)
        want = targets.get(name)
        tol = targets.get("k_tolerance" if name == "k0" else "angle_tolerance", 0.02 if name == "k0" else 1.0)
        # The calibration's own verdict (|mean - target| + z se <= tolerance, calibration/include/silo/
        # calibration/target_verdict.hpp) when the result carries it; a plain |error| <= tolerance otherwise.
        verdict, conf = "", ""
        if want is not None:
            if "target_" + name + "_reached" in r.scalars:
                z = r.scalars.get("target_" + name + "_z", 2.0)
                k = r.scalars.get("target_" + name + "_multiplier", z)  # z, or its Student t equivalent
                se_t = r.scalars.get("target_" + name + "_se", float("nan"))
                if r.scalars["target_" + name + "_reached"] >= 0.5:
                    verdict = "yes"
                elif np.isfinite(se_t) and abs(got - want) - k * se_t <= tol:
                    # Neither reached nor missed at z se: more seeds would decide (the three outcomes of
                    # calibration/include/silo/calibration/sequential_confirmation.hpp).
                    verdict = "undecided (se too large)"
                else:
                    verdict = "NO"
                verdict += f" (z = {fmt(z)}, k = {fmt(k)})" if abs(k - z) > 1e-9 else f" (z = {fmt(z)})"
                conf = fmt(r.scalars.get("target_" + name + "_confidence", float("nan")))
            else:
                verdict = "yes" if abs(got - want) <= tol else "NO"
        se = r.scalars.get("target_" + name + "_se")
        rows.append((name, fmt(got), fmt(sd) if sd is not None else "", fmt(se) if se is not None else "",
                     fmt(want) if want is not None else "not a target",
                     fmt(abs(got - want)) if want is not None else "", fmt(tol) if want is not None else "",
                     verdict, conf))
    # k_janssen = 0 is the material file's "not measured" (core/include/silo/core/macro_material.hpp).
    material = []
    for k, v in sorted(r.scalars.items()):
        if not k.startswith("material_"):
            continue
        key = k[len("material_"):]
        if key == "k_janssen" and v == 0:
            value = "not measured"
        elif key in not_measured:
            value = fmt(v, r.units.get(k, "")) + " (not measured: the default)"
        else:
            value = fmt(v, r.units.get(k, ""))
        material.append((key, value))
    return attrs, rows, material


def fmt(v, unit=""):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "n/a"
    a = abs(v)
    s = f"{v:.4g}" if (a == 0 or 1e-3 <= a < 1e6) else f"{v:.3e}"
    return f"{s} {unit}".strip()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--profile", default="")
    ap.add_argument("--total-seconds", type=float, default=float("nan"))
    ap.add_argument("--consistency", default="", help="consistency.h5 written by silo pipeline")
    ap.add_argument("--validation", default="same_material", choices=["same_material", "reproduction"])
    ap.add_argument("--silo", default="", help="the silo that ran the pipeline, e.g. 'silo 0.1.0, commit 1a2b3c4'")
    ap.add_argument("--reused", action="append", default=[],
                    help="a stage whose result the pipeline took from its cache (repeatable)")
    ap.add_argument("stages", nargs="+")
    a = ap.parse_args()
    results = [Result(*s.split("=", 1)) for s in a.stages]
    figs_dir = os.path.join(a.out, "report")
    os.makedirs(figs_dir, exist_ok=True)

    sections = []  # (title, html body, markdown lines)

    if a.consistency:
        c = read_consistency(a.consistency)
        if a.validation == "same_material":
            lead = (f"<p class='verdict'>FEM against the full-scale DEM silo of the same material, after filling: "
                    f"<b>{html.escape(c['verdict'].upper())}</b></p>"
                    "<p>Consistent: the FEM lies inside the DEM 5-95% band over at least 80% of the wall between 10% "
                    "and 90% of the fill height, and RMS(FEM - DEM mean) is at most the band's mean half-width; "
                    "undecided: fewer than 5 DEM members (a Student t interval of the mean is shown instead of a band).</p>")
            md_lead = [f"**FEM against the DEM silo of the same material, after filling: {c['verdict'].upper()}**", ""]
        else:
            lead = ("<p class='verdict'><b>Reproduction, not a consistency check</b>: the FEM and DEM stages run their "
                    "scenes as written (the benchmark's own pairing may model two different materials), so these "
                    "figures compare the two; they do not validate one against the other.</p>")
            md_lead = ["**Reproduction, not a consistency check** (the stages may model different materials)", ""]
        cols = ["comparison", "what", "DEM members", "band", "range", "FEM inside the band", "RMS(FEM - DEM mean)",
                "mean band half-width", "RMS / half-width", "verdict", "why"]
        rows = consistency_rows(c)
        table = ("<table><tr>" + "".join(f"<th>{x}</th>" for x in cols) + "</tr>"
                 + "".join("<tr>" + "".join(f"<td>{html.escape(x)}</td>" for x in r) + "</tr>" for r in rows) + "</table>")
        img = consistency_figure(c)
        body = lead + table
        md = md_lead + ["| " + " | ".join(cols[:-1]) + " |", "|" + "---|" * (len(cols) - 1)]
        md += ["| " + " | ".join(r[:-1]) + " |" for r in rows]
        if img:
            with open(os.path.join(figs_dir, "consistency.png"), "wb") as f:
                f.write(img)
            body += f'<img src="data:image/png;base64,{base64.b64encode(img).decode()}">'
            md += ["", "![consistency](report/consistency.png)"]
        sections.append(("Verdict: FEM against the DEM silo" if a.validation == "same_material"
                         else "FEM against DEM (reproduction)", body, md))

    rows, md = [], []
    for r in results:
        # A stage taken from the cache was computed by an earlier silo, possibly another commit
        # (the cache key holds the model versions, workflows/src/stage_cache.hpp): say which.
        origin = "reused from the cache" if r.stage in a.reused else "computed in this run"
        by = f"silo {r.prov.get('version', '?')}, commit {r.prov.get('git_commit', '?')}"
        rows.append(f"<tr><td>{r.stage}</td><td>{html.escape(r.scene.get('kind', ''))}</td>"
                    f"<td>{html.escape(r.scene.get('name', ''))}</td><td>{fmt(r.wall_time, 's')}</td>"
                    f"<td>{fmt(r.prov.get('threads'))}</td><td>{html.escape(str(r.prov.get('seeds', r.prov.get('seed', ''))))}</td>"
                    f"<td>{origin}</td><td>{html.escape(by)}</td></tr>")
        md.append(f"| {r.stage} | {r.scene.get('kind', '')} | {fmt(r.wall_time, 's')} | {origin} | {by} |")
    sections.append(("Cost of each stage",
                     "<table><tr><th>stage</th><th>kind</th><th>scene</th><th>wall time</th><th>threads</th><th>seed(s)</th>"
                     "<th>this run</th><th>computed by</th></tr>"
                     + "".join(rows) + f"</table><p>Total pipeline time: {fmt(a.total_seconds, 's')}.</p>",
                     ["| stage | kind | wall time | this run | computed by |", "|---|---|---|---|---|"] + md
                     + ["", f"Total: {fmt(a.total_seconds, 's')}"]))

    images = {}
    for state, title in (("filled", "Wall pressures after filling"), ("discharge", "Wall pressures during discharge")):
        img = profile_figure(results, state, title)
        if img:
            images[state] = img
            with open(os.path.join(figs_dir, f"profiles_{state}.png"), "wb") as f:
                f.write(img)
            rows, md = [], ["| stage | profile | max p_n (kPa) | at z (m) | p_n at the lowest point (kPa) |",
                            "|---|---|---|---|---|"]
            for r in results:
                for (st, src), p in sorted(r.profiles.items()):
                    if st != state or len(p["z"]) == 0:
                        continue
                    i = int(np.argmax(p["normal"]))
                    j = int(np.argmin(p["z"]))
                    cells = [r.stage, html.escape(p["label"]), fmt(p["normal"][i] / 1e3), fmt(p["z"][i]), fmt(p["normal"][j] / 1e3)]
                    rows.append("<tr>" + "".join(f"<td>{c}</td>" for c in cells) + "</tr>")
                    md.append("| " + " | ".join(cells) + " |")
            table = ("<table><tr><th>stage</th><th>profile</th><th>max p_n (kPa)</th><th>at z (m)</th>"
                     "<th>p_n at the lowest point (kPa)</th></tr>" + "".join(rows) + "</table>")
            sections.append((title, f'<img src="data:image/png;base64,{base64.b64encode(img).decode()}">' + table,
                             [f"![{title}](report/profiles_{state}.png)", ""] + md))

    fit_rows, fit_md = [], []
    for r in results:
        for name in ("janssen_k", "janssen_mu", "k", "mu"):
            if name in r.scalars:
                se = r.scalars.get(name + "_se")
                se_text = fmt(se) if se is not None else "given (not fitted)"
                fit_rows.append(f"<tr><td>{r.stage}</td><td>{name}</td><td>{fmt(r.scalars[name])}</td><td>{se_text}</td></tr>")
                fit_md.append(f"| {r.stage} | {name} | {fmt(r.scalars[name])} | {se_text} |")
    if fit_rows:
        sections.append(("Lateral pressure ratio and wall friction",
                         "<table><tr><th>stage</th><th>quantity</th><th>value</th><th>std. error</th></tr>"
                         + "".join(fit_rows) + "</table>",
                         ["| stage | quantity | value | std. error |", "|---|---|---|---|"] + fit_md))

    eq_rows, eq_md = [], []
    for r in results:
        if "equilibrium_error" in r.scalars:
            eq_rows.append(f"<tr><td>{r.stage}</td><td>{fmt(r.scalars['equilibrium_error'])}</td></tr>")
            eq_md.append(f"| {r.stage} | {fmt(r.scalars['equilibrium_error'])} |")
    if eq_rows:
        sections.append(("Vertical equilibrium (|weight - base - wall| / weight)",
                         "<table><tr><th>stage</th><th>relative error</th></tr>" + "".join(eq_rows) + "</table>",
                         ["| stage | relative error |", "|---|---|"] + eq_md))

    img = series_figure(results)
    if img:
        with open(os.path.join(figs_dir, "series.png"), "wb") as f:
            f.write(img)
        rows, md = [], ["| stage | series | quantity | first | last | min | max | finite points |", "|---|---|---|---|---|---|---|---|"]
        for r in results:
            for name, sr in sorted(r.series.items()):
                for k, v in sorted(sr.items()):
                    if k == "t" or k.endswith(("_p05", "_p95", "_std")) or len(v) != len(sr["t"]) or len(v) == 0:
                        continue
                    v = np.asarray(v, dtype=float)
                    v = v[np.isfinite(v)]  # e.g. no flow channel yet: the transition is undefined
                    if len(v) == 0:
                        continue
                    cells = [r.stage, name, k, fmt(float(v[0])), fmt(float(v[-1])), fmt(float(np.min(v))),
                             fmt(float(np.max(v))), str(len(v))]
                    rows.append("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in cells) + "</tr>")
                    md.append("| " + " | ".join(cells) + " |")
        table = ("<table><tr><th>stage</th><th>series</th><th>quantity</th><th>first</th><th>last</th><th>min</th>"
                 "<th>max</th><th>finite points</th></tr>" + "".join(rows) + "</table>")
        sections.append(("Time series (flow rate, solver steps, ...)",
                         f'<img src="data:image/png;base64,{base64.b64encode(img).decode()}">' + table,
                         ["![time series](report/series.png)", ""] + md))

    cal = calibration_rows(results)
    if cal:
        attrs, rows, material = cal
        head = (f"<p>Method: {html.escape(attrs.get('method', 'forward measurement'))}; model "
                f"{html.escape(attrs.get('model', ''))}; stopped: {html.escape(attrs.get('stop_reason', ''))}.</p>")
        cols = ["quantity", "reached (mean)", "sd over seeds", "se of the mean", "target", "abs. error", "tolerance",
                "verdict (yes: abs. error + k se <= tolerance; NO: abs. error - k se > tolerance; k = z, or its Student t equivalent)", "confidence"]
        table = ("<table><tr>" + "".join(f"<th>{c}</th>" for c in cols) + "</tr>"
                 + "".join("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in row) + "</tr>" for row in rows) + "</table>")
        mat = ("<p>Macro material handed to the FEM and analytic stages:</p><table><tr><th>key</th><th>value</th></tr>"
               + "".join(f"<tr><td>{k}</td><td>{html.escape(v)}</td></tr>" for k, v in material) + "</table>")
        md = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)] + ["| " + " | ".join(row) + " |" for row in rows]
        md += ["", "Material: " + ", ".join(f"{k} = {v}" for k, v in material)]
        sections.append(("Calibration against its targets", head + table + mat, md))

    img = discharge_figure(results)
    rows = discharge_rows(results)
    if img or rows:
        body, md = "", []
        if img:
            with open(os.path.join(figs_dir, "discharge_flow.png"), "wb") as f:
                f.write(img)
            body += f'<img src="data:image/png;base64,{base64.b64encode(img).decode()}">'
            md += ["![flow channels](report/discharge_flow.png)", ""]
        body += ("<table><tr><th>stage</th><th>quantity</th><th>value</th></tr>"
                 + "".join(f"<tr><td>{a}</td><td>{html.escape(b)}</td><td>{html.escape(c)}</td></tr>" for a, b, c in rows)
                 + "</table>")
        md += ["| stage | quantity | value |", "|---|---|---|"] + [f"| {a} | {b} | {c} |" for a, b, c in rows]
        sections.append(("Discharge: flow rate, flow channel and effective transition", body, md))

    sc_rows, sc_md = [], []
    for r in results:
        for k in sorted(r.scalars):
            if k.endswith(("_p05", "_p95", "_std")):
                continue
            sc_rows.append(f"<tr><td>{r.stage}</td><td>{k}</td><td>{fmt(r.scalars[k], r.units.get(k, ''))}</td></tr>")
    sections.append(("All scalar results", "<table><tr><th>stage</th><th>name</th><th>value</th></tr>" + "".join(sc_rows) + "</table>", []))

    prov = results[0].prov
    run_by = a.silo or f"silo {prov.get('version', '?')}, commit {prov.get('git_commit', '?')}"
    reused = f"; reused from the cache: {', '.join(a.reused)}" if a.reused else ""
    head = f"{html.escape(run_by)}, profile {html.escape(a.profile)}{html.escape(reused)}"
    body = "".join(f"<h2>{html.escape(t)}</h2>{b}" for t, b, _ in sections)
    page = ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>silo validation report</title>"
            "<style>body{font-family:sans-serif;max-width:1200px;margin:2em auto}table{border-collapse:collapse}"
            "td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}img{max-width:100%}</style></head><body>"
            f"<h1>silo validation report</h1><p>{head}</p>{body}</body></html>")
    tmp = os.path.join(a.out, ".report.html.partial")
    with open(tmp, "w") as f:
        f.write(page)
    os.replace(tmp, os.path.join(a.out, "report.html"))
    lines = [f"# silo validation report", "", head, ""]
    for t, _, m in sections:
        if m:
            lines += [f"## {t}", ""] + m + [""]
    tmp = os.path.join(a.out, ".summary.md.partial")
    with open(tmp, "w") as f:
        f.write("\n".join(lines))
    os.replace(tmp, os.path.join(a.out, "summary.md"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
