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
                        if not isinstance(p, h5py.Group) or "z" not in p or ("normal" not in p and "normal_change" not in p):
                            continue
                        entry = {k: p[k][()] for k in p.keys() if isinstance(p[k], h5py.Dataset)}
                        entry["label"] = text(p.attrs.get("label", src))
                        self.profiles[(state, src)] = entry
            self.series, self.series_units, self.series_attrs = {}, {}, {}
            if "series" in f:
                def visit(name, obj):
                    if isinstance(obj, h5py.Group) and "t" in obj:
                        sets = {k: obj[k] for k in obj.keys() if isinstance(obj[k], h5py.Dataset)}
                        self.series[name] = {k: d[()] for k, d in sets.items()}
                        self.series_attrs[name] = dict(obj.attrs)
                        for k, d in sets.items():
                            self.series_units[(name, k)] = text(d.attrs.get("unit", ""))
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
            if st != state or "normal" not in p:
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


def abscissa_label(group_attrs, unit):
    """The series' abscissa: a time in s, or, for a quasi-static analysis, the pseudo-time its
    group names in its "abscissa" attribute (the FEM gate displacement, workflows/src/run_fem.cpp)."""
    if unit == "s":
        return "t (s)"
    note = text(group_attrs.get("abscissa", ""))
    if unit == "m" and "displacement" in note:
        return "gate displacement (m)"
    return f"abscissa ({unit})" if unit else "abscissa (-)"


def series_quantities(s):
    """The curves of one series group: every dataset of the abscissa's length but the abscissa,
    its copies and its band edges."""
    t = s["t"]
    return [k for k in sorted(s) if k not in ("t", "u") and not k.endswith(("_p05", "_p95", "_std"))
            and len(s[k]) == len(t)]


def series_figure(results):
    """One panel per quantity (never two quantities on one axis), with its unit on the axis and
    the ensemble band where the result carries one."""
    panels = [(r, name, s, k) for r in results for name, s in sorted(r.series.items()) for k in series_quantities(s)]
    if not panels:
        return None
    cols = 2
    rows = (len(panels) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(12, 2.6 * rows), squeeze=False)
    for ax, (r, name, s, k) in zip(axes.flat, panels):
        t = s["t"]
        line, = ax.plot(t, s[k], lw=1.2)
        if k + "_p05" in s and k + "_p95" in s:
            ax.fill_between(t, s[k + "_p05"], s[k + "_p95"], color=line.get_color(), alpha=0.25, label="5-95% band")
            ax.legend(fontsize=7, loc="best")
        unit = r.series_units.get((name, k), "")
        ax.set_ylabel(f"{k} ({unit})" if unit else f"{k} (-)", fontsize=8)
        ax.set_xlabel(abscissa_label(r.series_attrs.get(name, {}), r.series_units.get((name, "t"), "")), fontsize=8)
        ax.set_title(f"{r.stage}: {name}", fontsize=9)
        ax.grid(True, alpha=0.3)
    for ax in list(axes.flat)[len(panels):]:
        ax.set_visible(False)
    fig.tight_layout()
    return png(fig)


def instant_states(results):
    """The discharge instants the DEM results hold as profile states t_<time>, sorted by time."""
    times = set()
    for r in results:
        for (st, _src) in r.profiles:
            if st.startswith("t_"):
                try:
                    times.add((float(st[2:]), st))
                except ValueError:
                    pass
    return sorted(times)


def band(ax, z, p, key, scale, colour, label):
    """Draws the mean of `key` and its 5-95% band when the profile carries one."""
    line, = ax.plot(p[key] * scale, z, color=colour, lw=2.0, label=label)
    if key + "_p05" in p and key + "_p95" in p:
        ax.fill_betweenx(z, p[key + "_p05"] * scale, p[key + "_p95"] * scale, color=colour, alpha=0.25,
                         label=label + ": 5-95% band")
    return line


def mean_profile(r, state):
    """The profile of both walls' mean (DEM), else the first one of the state with a normal."""
    cands = [(src, p) for (st, src), p in sorted(r.profiles.items()) if st == state]
    for src, p in cands:
        if "mean" in src and "cg" in src:
            return src, p
    for src, p in cands:
        if "mean" in src:
            return src, p
    return cands[0] if cands else (None, None)


def instants_figure(results):
    """Wall normal pressure at each DEM discharge instant (top row) and its change from the
    filled state (bottom row), with the FEM's flow-initiation state drawn on every panel: the
    quasi-static FEM has no time, so it is the same curve at each instant."""
    instants = instant_states(results)
    if not instants:
        return None
    fem = next((r for r in results if ("discharge", "fem_right") in r.profiles), None)
    fig, axes = plt.subplots(2, len(instants), figsize=(3.6 * len(instants), 10), sharey=True, squeeze=False)
    for j, (t, state) in enumerate(instants):
        for r in results:
            src, p = mean_profile(r, state)
            if p is None:
                continue
            band(axes[0][j], p["z"], p, "normal", 1e-3, "tab:orange", f"{r.stage} (DEM)")
            if "normal_change" in p:
                band(axes[1][j], p["z"], p, "normal_change", 1e-3, "tab:orange", f"{r.stage} (DEM)")
        if fem is not None:
            p = fem.profiles[("discharge", "fem_right")]
            axes[0][j].plot(p["normal"] * 1e-3, p["z"], color="tab:blue", lw=1.5, label=f"{fem.stage}: flow initiation")
            ch = fem.profiles.get(("discharge", "fem_right_change"))
            if ch is not None:
                axes[1][j].plot(ch["normal_change"] * 1e-3, ch["z"], color="tab:blue", lw=1.5,
                                label=f"{fem.stage}: flow initiation")
        axes[0][j].set_title(f"t = {t:g} s", fontsize=10)
        axes[0][j].set_xlabel("wall normal pressure (kPa)")
        axes[1][j].set_xlabel("change from filling (kPa)")
        axes[1][j].axvline(0.0, color="k", lw=0.6)
        for ax in (axes[0][j], axes[1][j]):
            ax.grid(True, alpha=0.3)
    for row in axes:
        row[0].set_ylabel("z (m)")
    axes[0][0].legend(fontsize=7, loc="upper right")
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


def sorted_instants(names):
    """(t, name) of the group names like t_0.2, t_1, sorted by time."""
    out = []
    for n in names:
        try:
            out.append((float(n[2:]), n))
        except ValueError:
            continue
    return sorted(out)


def dem_flow_panels(r, f):
    """One panel of the DEM speed field and flow channel at every stored instant (the ensemble's
    first member, or the single run)."""
    root = f["fields"] if "fields/velocity" in f else (f["members/0/fields"] if "members/0/fields/velocity" in f else None)
    if root is None:
        return []
    panels = []
    for t, n in sorted_instants(list(root["velocity"].keys())):
        v = root["velocity"][n]
        field = {k: v[k][()] for k in ("x", "z", "speed")}
        ch = root["flow_channel"][n] if "flow_channel" in root and n in root["flow_channel"] else None
        rel = root["flow_channel_relative"][n] if "flow_channel_relative" in root and n in root["flow_channel_relative"] else None
        if rel is not None:
            field["relative"] = {k: rel[k][()] for k in ("x_left", "x_right", "z")}
            field["relative_fraction"] = float(rel.attrs.get("channel_fraction", float("nan")))
            field["relative_transition"] = float(rel.attrs.get("transition_height_m", float("nan")))
        panels.append(("dem", r.stage, t, field,
                       {k: ch[k][()] for k in ("x_left", "x_right", "z")} if ch is not None else None,
                       float(ch.attrs.get("transition_height_m", float("nan"))) if ch is not None else float("nan")))
    return panels


def fem_flow_panel(r, f):
    """The FEM's flowing zone at flow initiation with its channel boundary, if the result has it."""
    if "fields/flowing" not in f or "fields/mesh/nodes" not in f:
        return []
    nodes = f["fields/mesh/nodes"][()]
    elems = f["fields/mesh/elements"][()].reshape(-1, 4)
    value = f["fields/flow_ratio"][()] if "fields/flow_ratio" in f else f["fields/flowing"][()]
    cb = f["profiles/discharge/channel_boundary"] if "profiles/discharge/channel_boundary" in f else None
    return [("fem", r.stage, None, {"nodes": nodes, "elems": elems, "value": value},
             {"x": cb["x"][()], "z": cb["z"][()]} if cb is not None else None,
             r.scalars.get("effective_transition_height", float("nan")))]


def dem_speed_limit(panels):
    """The colour scale's top for every DEM panel: the 95th percentile of the cell speeds, so that
    the outlet's jet (several m/s) does not paint the column above it one colour, and the same
    at every instant so that the panels compare."""
    speeds = [np.asarray(f["speed"], dtype=float).ravel() for kind, _, _, f, _, _ in panels if kind == "dem"]
    speeds = np.concatenate(speeds) if speeds else np.array([])
    speeds = speeds[np.isfinite(speeds)]
    return float(np.percentile(speeds, 95)) if len(speeds) else 1.0


def draw_dem_flow(fig, ax, stage, t, field, ch, vmax):
    x, z, sp = field["x"], field["z"], np.ma.masked_invalid(field["speed"])
    m = ax.pcolormesh(x, z, sp, shading="nearest", cmap="viridis", vmin=0.0, vmax=vmax)
    fig.colorbar(m, ax=ax, label=f"mean disc speed (m/s, clipped at {vmax:.2g})", extend="max")
    if ch is not None:
        ok = np.isfinite(ch["x_left"])
        ax.plot(ch["x_left"][ok], ch["z"][ok], "r-", lw=1.2, label="channel: speed above the absolute criterion")
        ax.plot(ch["x_right"][ok], ch["z"][ok], "r-", lw=1.2)
    rel = field.get("relative")
    if rel is not None:
        ok = np.isfinite(rel["x_left"])
        label = f"channel: descends at >= {field['relative_fraction']:g} x the centre line"
        ax.plot(rel["x_left"][ok], rel["z"][ok], color="tab:orange", lw=2.2, label=label)
        ax.plot(rel["x_right"][ok], rel["z"][ok], color="tab:orange", lw=2.2)
        zr = field["relative_transition"]
        if np.isfinite(zr):
            ax.axhline(zr, color="tab:orange", ls="--", lw=1.5, label=f"its effective transition {zr:.2f} m")
    ax.set_title(f"{stage}: DEM speed at t = {t:g} s", fontsize=9)


def draw_fem_flow(fig, ax, stage, field, ch):
    from matplotlib.collections import PolyCollection
    polys = field["nodes"][field["elems"]]
    # The outlet cells move several times the mean: clip so that the channel stays visible.
    pc = PolyCollection(polys, array=np.asarray(field["value"], dtype=float), cmap="viridis", edgecolors="face",
                        linewidths=0.2, clim=(0.0, 2.0))
    ax.add_collection(pc)
    ax.autoscale_view()
    fig.colorbar(pc, ax=ax, label="downward speed / continuity mean speed (clipped at 2)")
    if ch is not None and len(ch["x"]):
        ax.plot(ch["x"], ch["z"], "r-", lw=2, label="flow-channel boundary")
    ax.set_title(f"{stage}: FEM at flow initiation (half model)", fontsize=9)


def discharge_figure(results):
    """The DEM speed field with its flow channel at every instant, and the FEM's flowing zone at
    flow initiation with its channel boundary; effective transitions dashed."""
    panels = []
    for r in results:
        with h5py.File(r.path, "r") as f:
            panels += dem_flow_panels(r, f) or fem_flow_panel(r, f)
    if not panels:
        return None
    cols = min(len(panels), 3)
    rows = (len(panels) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(5.5 * cols, 8 * rows), squeeze=False)
    vmax = dem_speed_limit(panels)
    for ax, (kind, stage, t, field, ch, z_eff) in zip(axes.flat, panels):
        if kind == "dem":
            draw_dem_flow(fig, ax, stage, t, field, ch, vmax)
        else:
            draw_fem_flow(fig, ax, stage, field, ch)
        if np.isfinite(z_eff):
            ax.axhline(z_eff, color="w", ls="--", lw=1.5, label=f"effective transition {z_eff:.2f} m")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("z (m)")
        ax.set_aspect("equal", adjustable="box")
        ax.legend(fontsize=7, loc="lower right", framealpha=0.9)
    for ax in list(axes.flat)[len(panels):]:
        ax.set_visible(False)
    fig.tight_layout()
    return png(fig)


def hopper_height(results):
    """The hopper's height from a stage's effective scene (/scene/effective), 0 without one."""
    import tomllib
    for r in results:
        with h5py.File(r.path, "r") as f:
            if "scene/effective" not in f:
                continue
            try:
                geometry = tomllib.loads(text(f["scene/effective"][()])).get("geometry", {})
            except tomllib.TOMLDecodeError:
                continue
            if geometry.get("bottom") == "hopper":
                return float(geometry.get("hopper_height", 0.0))
    return 0.0


def hopper_states(results):
    """The states that hold DEM hopper-wall profiles: filled first, then the instants by time."""
    states = {st for r in results for (st, src) in r.profiles if src.startswith("dem_hopper_")}
    timed = sorted((float(st[2:]), st) for st in states if st.startswith("t_"))
    return (["filled"] if "filled" in states else []) + [st for _, st in timed]


def hopper_figure(results, hh):
    """Normal pressure on the inclined walls of the hopper (both DEM walls with their bands, the
    FEM's right wall below the transition) after filling and at each DEM instant; the FEM's
    discharge state is its flow initiation, drawn at every instant."""
    states = hopper_states(results)
    if not states or hh <= 0:
        return None
    fig, axes = plt.subplots(1, len(states), figsize=(3.8 * len(states), 6.5), sharey=True, squeeze=False)
    for ax, state in zip(axes[0], states):
        for r in results:
            if state == "filled" and r.stage.endswith("_discharge") and any(q.stage.endswith("_fill") for q in results):
                continue
            for side, colour in (("left", "tab:orange"), ("right", "tab:red")):
                p = r.profiles.get((state, f"dem_hopper_{side}_cg"))
                if p is not None:
                    band(ax, p["z"], p, "normal", 1e-3, colour, f"{r.stage}: DEM {side} hopper wall")
            fem_state = "filled" if state == "filled" else "discharge"
            p = r.profiles.get((fem_state, "fem_right"))
            if p is not None and (state == "filled") == r.stage.endswith("_fill"):
                below = p["z"] <= hh
                ax.plot(p["normal"][below] * 1e-3, p["z"][below], color="tab:blue", lw=1.5,
                        label=f"{r.stage}: FEM" + ("" if state == "filled" else " at flow initiation"))
        ax.set_title("after filling" if state == "filled" else f"t = {state[2:]} s", fontsize=10)
        ax.set_xlabel("hopper wall normal pressure (kPa)")
        ax.set_ylim(0, hh)
        ax.grid(True, alpha=0.3)
    axes[0][0].set_ylabel("z above the outlet (m)")
    axes[0][0].legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    return png(fig)


def hopper_section(results, figs_dir):
    hh = hopper_height(results)
    img = hopper_figure(results, hh)
    if not img:
        return None
    cols = ["stage", "state", "profile", "max p_n (kPa)", "at z (m)", "p_n at the lowest point, near the outlet (kPa)",
            "at z (m)"]
    rows = []
    for state in hopper_states(results):
        for r in results:
            for (st, src), p in sorted(r.profiles.items()):
                keep = src.startswith("dem_hopper_") or (src == "fem_right" and r.stage.startswith("fem_"))
                if st != state or not keep or "normal" not in p or len(p["z"]) == 0:
                    continue
                below = p["z"] <= hh
                z, pn = p["z"][below], p["normal"][below]
                if len(z) == 0:
                    continue
                i, j = int(np.argmax(pn)), int(np.argmin(z))
                rows.append((r.stage, state, p["label"], fmt(pn[i] / 1e3), fmt(z[i]), fmt(pn[j] / 1e3), fmt(z[j])))
    return ("Hopper walls (exercise 3)", embed(figs_dir, "hopper_walls.png", img) + html_table(cols, rows),
            ["![hopper walls](report/hopper_walls.png)", ""] + md_table(cols, rows))


def fast_particles_figure(results, threshold=1.0):
    """The benchmark's picture of the flow (docs/benchmark.md): every disc at each instant as a
    dot, and a vector for each disc faster than `threshold` (1 m/s), for the first member."""
    panels = []
    for r in results:
        with h5py.File(r.path, "r") as f:
            root = f["fields"] if "fields/instant_particles" in f else (
                f["members/0/fields"] if "members/0/fields/instant_particles" in f else None)
            if root is None:
                continue
            for t, n in sorted_instants(list(root["instant_particles"].keys())):
                g = root["instant_particles"][n]
                panels.append((r.stage, t, {k: g[k][()] for k in ("x", "y", "vx", "vy")}))
    if not panels:
        return None
    cols = min(len(panels), 5)
    rows = (len(panels) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(3.4 * cols, 7.5 * rows), squeeze=False)
    for ax, (stage, t, p) in zip(axes.flat, panels):
        speed = np.hypot(p["vx"], p["vy"])
        fast = speed > threshold
        ax.scatter(p["x"], p["y"], s=0.3, color="0.75", rasterized=True)
        q = ax.quiver(p["x"][fast], p["y"][fast], p["vx"][fast], p["vy"][fast], speed[fast], cmap="plasma",
                      angles="xy", scale_units="xy", scale=4.0, width=0.004)
        ax.set_title(f"{stage}: t = {t:g} s, {int(fast.sum())} discs > {threshold:g} m/s", fontsize=8)
        ax.set_xlabel("x (m)")
        ax.set_aspect("equal", adjustable="box")
        if fast.any():
            fig.colorbar(q, ax=ax, label="speed (m/s)", shrink=0.6)
    for ax in list(axes.flat)[len(panels):]:
        ax.set_visible(False)
    axes[0][0].set_ylabel("z (m)")
    fig.tight_layout()
    return png(fig)


def descent_figure(results):
    """Wall against centre-line descent at every instant, one thin line per ensemble member: near
    1 the wall layer descends with the core (mass flow), near 0 it rests (funnel flow)."""
    panels = []
    for r in results:
        with h5py.File(r.path, "r") as f:
            roots = [f["members"][m]["fields"] for m in sorted(f["members"], key=int) if "fields/descent" in f["members"][m]] \
                if "members" in f else ([f["fields"]] if "fields/descent" in f else [])
            if not roots:
                continue
            for t, n in sorted_instants(list(roots[0]["descent"].keys())):
                curves = [(g["descent"][n]["z"][()], g["descent"][n]["ratio"][()]) for g in roots if n in g["descent"]]
                panels.append((r.stage, t, curves))
    if not panels:
        return None
    fig, axes = plt.subplots(1, len(panels), figsize=(3.2 * len(panels), 6.5), sharey=True, squeeze=False)
    for ax, (stage, t, curves) in zip(axes[0], panels):
        for z, ratio in curves:
            ax.plot(ratio, z, lw=0.9, alpha=0.8)
        ax.axvline(1.0, color="k", lw=0.6)
        ax.set_xlim(-0.2, 1.6)
        ax.set_title(f"{stage}: t = {t:g} s", fontsize=9)
        ax.set_xlabel("wall / centre-line descent (-)")
        ax.grid(True, alpha=0.3)
    axes[0][0].set_ylabel("z (m)")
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
                                   ("effective transition at t = 1 s, relative channel", "transition_height_relative_t1",
                                    "m"),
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


def embed(figs_dir, name, img):
    """Writes the figure beside the report and returns its inline <img> (the HTML stands alone)."""
    with open(os.path.join(figs_dir, name), "wb") as f:
        f.write(img)
    return f'<img alt="{html.escape(name)}" src="data:image/png;base64,{base64.b64encode(img).decode()}">'


def html_table(cols, rows):
    return ("<table><tr>" + "".join(f"<th>{html.escape(c)}</th>" for c in cols) + "</tr>"
            + "".join("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in row) + "</tr>" for row in rows)
            + "</table>")


def md_table(cols, rows):
    return (["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
            + ["| " + " | ".join(str(c) for c in row) + " |" for row in rows])


def verdict_class(v):
    v = v.lower()
    if v.startswith(("yes", "consistent", "pass")):
        return "pass"
    if v.startswith(("no", "inconsistent", "fail")):
        return "fail"
    return "undecided"


def verdict_rows(consistency, calibration, results):
    """Every check the stages decided, with its measured value, its target and its verdict, as
    the result files state them (consistency.h5, the calibration's targets, the FEM discharge's
    flow initiation): the report repeats verdicts, it never makes one."""
    rows = []
    if consistency is not None:
        for i in consistency["items"]:
            ratio = i["name"].startswith("discharge_ratio")
            k, unit = (1.0, "") if ratio else (1e-3, "kPa")
            measured = (f"{fmt(100 * i.get('fraction_inside', float('nan')), '%')} inside; RMS "
                        f"{fmt(i.get('rms', float('nan')) * k, unit)} = {fmt(i.get('rms_over_half_width'))} x half-width")
            rows.append((f"FEM vs DEM: {i.get('what', i['name'])}", measured,
                         i.get("criterion", "the band and RMS rule of core/consistency.hpp"),
                         i.get("verdict", "")))
    if calibration is not None:
        for name, got, _sd, se, want, err, tol, verdict, _conf in calibration[1]:
            if want == "not a target":
                continue
            rows.append((f"calibration: {name}", f"{got} (se {se})" if se else got, f"{want} +- {tol}",
                         verdict.split(" (")[0]))
    for r in results:
        if "flow_initiated" in r.scalars:
            rows.append((f"{r.stage}: the flow initiates", "yes" if r.scalars["flow_initiated"] >= 0.5 else "no",
                         "the gate reaction reaches its residual", "yes" if r.scalars["flow_initiated"] >= 0.5 else "NO"))
    return rows


def verdict_section(consistency, calibration, results):
    rows = verdict_rows(consistency, calibration, results)
    if not rows:
        return None
    cols = ["check", "measured", "target or reference", "verdict"]
    body = ("<table class='verdicts'><tr>" + "".join(f"<th>{c}</th>" for c in cols) + "</tr>"
            + "".join(f"<tr class='{verdict_class(v)}'>" + "".join(f"<td>{html.escape(x)}</td>" for x in (c, m, t, v))
                      + "</tr>" for c, m, t, v in rows) + "</table>")
    counts = {k: sum(verdict_class(r[3]) == k for r in rows) for k in ("pass", "fail", "undecided")}
    lead = f"<p>{counts['pass']} passed, {counts['fail']} failed, {counts['undecided']} undecided.</p>"
    md = [f"{counts['pass']} passed, {counts['fail']} failed, {counts['undecided']} undecided.", ""] + md_table(cols, rows)
    return ("Verdicts", lead + body, md)


def consistency_section(c, validation, figs_dir):
    if validation == "same_material":
        lead = (f"<p class='verdict'>FEM against the full-scale DEM silo of the same material, after filling: "
                f"<b>{html.escape(c['verdict'].upper())}</b></p>"
                "<p>Consistent: the FEM lies inside the DEM 5-95% band over at least 80% of the wall between 10% "
                "and 90% of the fill height, and RMS(FEM - DEM mean) is at most the band's mean half-width; "
                "undecided: fewer than 5 DEM members (a Student t interval of the mean is shown instead of a band).</p>")
        md = [f"**FEM against the DEM silo of the same material, after filling: {c['verdict'].upper()}**", ""]
        title = "Verdict: FEM against the DEM silo"
    else:
        lead = ("<p class='verdict'><b>Reproduction, not a consistency check</b>: the FEM and DEM stages run their "
                "scenes as written (the benchmark's own pairing may model two different materials), so these "
                "figures compare the two; they do not validate one against the other.</p>")
        md = ["**Reproduction, not a consistency check** (the stages may model different materials)", ""]
        title = "FEM against DEM (reproduction)"
    cols = ["comparison", "what", "DEM members", "band", "range", "FEM inside the band", "RMS(FEM - DEM mean)",
            "mean band half-width", "RMS / half-width", "verdict"]
    # The reason each item carries repeats these columns in a sentence (the log's form): not shown.
    rows = [r[:-1] for r in consistency_rows(c)]
    body = lead + html_table(cols, rows)
    md += md_table(cols, rows)
    img = consistency_figure(c)
    if img:
        body += embed(figs_dir, "consistency.png", img)
        md += ["", "![consistency](report/consistency.png)"]
    return (title, body, md)


def cost_section(results, reused, total_seconds):
    rows, md_rows = [], []
    for r in results:
        # A stage taken from the cache was computed by an earlier silo, possibly another commit
        # (the cache key holds the model versions, workflows/src/stage_cache.hpp): say which.
        origin = "reused from the cache" if r.stage in reused else "computed in this run"
        by = f"silo {r.prov.get('version', '?')}, commit {r.prov.get('git_commit', '?')}"
        rows.append((r.stage, r.scene.get("kind", ""), r.scene.get("name", ""), fmt(r.wall_time, "s"),
                     fmt(r.prov.get("threads")), str(r.prov.get("seeds", r.prov.get("seed", ""))), origin, by))
        md_rows.append((r.stage, r.scene.get("kind", ""), fmt(r.wall_time, "s"), origin, by))
    cols = ["stage", "kind", "scene", "wall time", "threads", "seed(s)", "this run", "computed by"]
    return ("Cost of each stage", html_table(cols, rows) + f"<p>Total pipeline time: {fmt(total_seconds, 's')}.</p>",
            md_table(["stage", "kind", "wall time", "this run", "computed by"], md_rows)
            + ["", f"Total: {fmt(total_seconds, 's')}"])


ACCURACY_ROWS = (  # key in the [profile_accuracy] table (bench/profile_trade.py), what it measures, unit
    ("fem_filled_rms_relative", "FEM filled wall pressure: RMS difference over 10-90 % of the fill depth", "%"),
    ("fem_discharge_rms_relative", "FEM discharge wall pressure: RMS difference", "%"),
    ("dem_filled_rms_relative", "DEM filled wall pressure (ensemble mean): RMS difference", "%"),
    ("dem_t1_rms_relative", "DEM wall pressure at t = 1 s: RMS difference", "%"),
    ("flow_rate_relative", "DEM flow rate: relative difference", "%"),
    ("flow_rate_se_relative", "DEM flow rate: standard error of that difference", "%"),
    ("jammed_fraction_quick", "DEM discharge members that jammed, this profile", "%"),
    ("jammed_fraction_full", "DEM discharge members that jammed, full profile", "%"),
    ("phi_i_difference_deg", "calibrated phi_i: difference", "deg"),
    ("members_rms_relative", "alone: fewer DEM members (subsets of the full ensemble)", "%"),
    ("fem_fill_numerics_rms_relative", "alone: the FEM filling's mesh and layers", "%"),
    ("fem_fill_material_rms_relative", "alone: the calibration's material, in the full FEM filling", "%"),
    ("filled_verdict_agrees", "filled verdict the same as the full profile's", "yes/no"),
    ("time_ratio", "full profile's wall time / this profile's", ""),
)


def accuracy_section(path, profile):
    """The profile's measured cost in accuracy against the full profile, quoted as measured."""
    import tomllib
    with open(path, "rb") as f:
        t = tomllib.load(f)["profile_accuracy"]
    rows = []
    for key, label, unit in ACCURACY_ROWS:
        if key not in t:
            continue
        if unit == "yes/no":
            rows.append((label, "yes" if t[key] == 1 else "no"))
        else:
            v = t[key] * 100 if unit == "%" else t[key]
            rows.append((label, f"{v:.3g}{' ' + unit if unit else ''}"))
    source = t.get("name", "")
    headline = [f"{what} within {100 * t[key]:.2g} % RMS of the full profile's"
                for key, what in (("fem_filled_rms_relative", "FEM filled wall pressure"),
                                  ("dem_filled_rms_relative", "DEM filled wall pressure")) if key in t]
    if "time_ratio" in t:
        headline.append(f"at 1/{t['time_ratio']:.2g} of its time")
    if t.get("filled_verdict_agrees") == 0:
        headline.append("and its filled verdict differs from the full profile's")
    intro = (f"{profile}: " + ", ".join(headline) + ". " if headline else "") + (
        f"A measurement of one pair of runs ({source}), not of this run; pressures are compared against the "
        "depth below the surface.")
    cols = ["quantity (this profile against the full profile)", "measured"]
    return (f"What the {profile} profile costs in accuracy", f"<p>{html.escape(intro)}</p>" + html_table(cols, rows),
            [intro, ""] + md_table(cols, rows))


def profile_section(results, state, title, figs_dir):
    img = profile_figure(results, state, title)
    if not img:
        return None
    cols = ["stage", "profile", "max p_n (kPa)", "at z (m)", "p_n at the lowest point (kPa)"]
    rows = []
    for r in results:
        for (st, src), p in sorted(r.profiles.items()):
            if st != state or len(p["z"]) == 0 or "normal" not in p:
                continue
            i = int(np.argmax(p["normal"]))
            j = int(np.argmin(p["z"]))
            rows.append((r.stage, p["label"], fmt(p["normal"][i] / 1e3), fmt(p["z"][i]), fmt(p["normal"][j] / 1e3)))
    return (title, embed(figs_dir, f"profiles_{state}.png", img) + html_table(cols, rows),
            [f"![{title}](report/profiles_{state}.png)", ""] + md_table(cols, rows))


def surface_figure(results):
    """The DEM's top surface (the top of the highest disc in each bin) after filling and at each
    instant of the discharge, the first member's, with the repose angle the result states."""
    curves = []
    for r in results:
        with h5py.File(r.path, "r") as f:
            root = f["members/0/profiles"] if "members/0/profiles" in f else (f["profiles"] if "profiles" in f else None)
            if root is None:
                continue
            states = [("filled", "filled")] + [(f"t = {t:g} s", n) for t, n in sorted_instants(list(root.keys()))]
            for label, n in states:
                if n in root and "surface" in root[n] and "x" in root[n]["surface"]:
                    curves.append((r.stage, label, root[n]["surface"]["x"][()], root[n]["surface"]["z"][()]))
    # A discharge result repeats its filling's filled surface.
    seen, unique = set(), []
    for stage, label, x, z in curves:
        if label == "filled" and "filled" in seen:
            continue
        seen.add(label)
        unique.append((stage, label, x, z))
    if not unique:
        return None
    fig, ax = plt.subplots(figsize=(10, 4.5))
    for stage, label, x, z in unique:
        ax.plot(x, z, lw=1.8 if label == "filled" else 1.1, label=f"{stage}: {label}")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("top of the discs, z (m)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    return png(fig)


def surface_section(results, figs_dir):
    img = surface_figure(results)
    if not img:
        return None
    rows = [(r.stage, k, fmt(r.scalars[k], "deg")) for r in results for k in sorted(r.scalars)
            if k.startswith("repose_angle_deg") and not k.endswith(("_p05", "_p95", "_std"))]
    cols = ["stage", "quantity", "value"]
    return ("Top surface", "<p>The DEM's top surface, first member.</p>" + embed(figs_dir, "surface.png", img)
            + html_table(cols, rows), ["![top surface](report/surface.png)", ""] + md_table(cols, rows))


def instants_section(results, figs_dir):
    img = instants_figure(results)
    if not img:
        return None
    note = ("<p>Top: the wall normal pressure at each instant of the DEM discharge (both walls' mean, ensemble "
            "mean and 5-95% band); bottom: its change from the filled state. The quasi-static FEM has no time: "
            "its flow-initiation state is drawn on every panel.</p>")
    cols = ["stage", "instant", "max p_n (kPa)", "at z (m)", "largest rise from filling (kPa)", "at z (m)",
            "largest fall from filling (kPa)", "at z (m)"]
    rows = []
    fem = next((r for r in results if ("discharge", "fem_right_change") in r.profiles), None)
    for t, state in instant_states(results):
        for r in results:
            _src, p = mean_profile(r, state)
            if p is not None and "normal_change" in p:
                rows.append((r.stage, f"t = {t:g} s") + extremes(p["z"], p["normal"], p["normal_change"]))
    if fem is not None:
        p = fem.profiles[("discharge", "fem_right")]
        ch = fem.profiles[("discharge", "fem_right_change")]
        rows.append((fem.stage, "flow initiation") + extremes(ch["z"], np.interp(ch["z"], p["z"], p["normal"]),
                                                              ch["normal_change"]))
    return ("Wall pressures at the discharge instants",
            note + embed(figs_dir, "profiles_instants.png", img) + html_table(cols, rows),
            ["![instants](report/profiles_instants.png)", ""] + md_table(cols, rows))


def extremes(z, normal, change):
    """Where the profile's pressure and its change from filling are largest (cells of a table)."""
    i, j, k = int(np.argmax(normal)), int(np.argmax(change)), int(np.argmin(change))
    return (fmt(normal[i] / 1e3), fmt(z[i]), fmt(change[j] / 1e3), fmt(z[j]), fmt(change[k] / 1e3), fmt(z[k]))


def janssen_names(results):
    """The Janssen fits' k and mu: of the filled state, and of each discharge instant
    (janssen_k_t1, ...), in the order filled, then by instant."""
    names = ["janssen_k", "janssen_mu", "k", "mu"]
    for r in results:
        for k in sorted(r.scalars):
            if k.startswith(("janssen_k_t", "janssen_mu_t")) and "_se" not in k and k not in names \
                    and not k.endswith(("_p05", "_p95", "_std")):
                names.append(k)
    return names


def scalar_section(results, names, title, cols):
    rows = []
    for r in results:
        for name in names:
            if name in r.scalars:
                base, _, instant = name.rpartition("_t") if name.startswith("janssen_") and "_t" in name else (name, "", "")
                se = r.scalars.get(f"{base}_se_t{instant}" if instant else name + "_se")
                rows.append((r.stage, name, fmt(r.scalars[name]), fmt(se) if se is not None else "given (not fitted)"))
    if not rows:
        return None
    return (title, html_table(cols, rows), md_table(cols, rows))


def series_rows(results):
    rows = []
    for r in results:
        for name, sr in sorted(r.series.items()):
            for k in series_quantities(sr):
                v = np.asarray(sr[k], dtype=float)
                v = v[np.isfinite(v)]  # e.g. no flow channel yet: the transition is undefined
                if len(v) == 0:
                    continue
                rows.append((r.stage, name, k, r.series_units.get((name, k), "") or "-", fmt(float(v[0])),
                             fmt(float(v[-1])), fmt(float(np.min(v))), fmt(float(np.max(v))), str(len(v))))
    return rows


def series_section(results, figs_dir):
    img = series_figure(results)
    if not img:
        return None
    cols = ["stage", "series", "quantity", "unit", "first", "last", "min", "max", "finite points"]
    rows = series_rows(results)
    return ("Time series (flow rate, porosity, repose, gate reaction, ...)",
            embed(figs_dir, "series.png", img) + html_table(cols, rows),
            ["![time series](report/series.png)", ""] + md_table(cols, rows))


def calibration_section(cal):
    attrs, rows, material = cal
    head = (f"<p>Method: {html.escape(attrs.get('method', 'forward measurement'))}; model "
            f"{html.escape(attrs.get('model', ''))}; stopped: {html.escape(attrs.get('stop_reason', ''))}.</p>")
    cols = ["quantity", "reached (mean)", "sd over seeds", "se of the mean", "target", "abs. error", "tolerance",
            "verdict (yes: abs. error + k se <= tolerance; NO: abs. error - k se > tolerance; k = z, or its Student t equivalent)",
            "confidence"]
    mat = "<p>Macro material handed to the FEM and analytic stages:</p>" + html_table(["key", "value"], material)
    md = md_table(cols, rows) + ["", "Material: " + ", ".join(f"{k} = {v}" for k, v in material)]
    return ("Calibration against its targets", head + html_table(cols, rows) + mat, md)


def discharge_section(results, figs_dir):
    img = discharge_figure(results)
    rows = discharge_rows(results)
    if not (img or rows):
        return None
    body, md = "", []
    if img:
        body += embed(figs_dir, "discharge_flow.png", img)
        md += ["![flow channels](report/discharge_flow.png)", ""]
    fast = fast_particles_figure(results)
    if fast:
        body += ("<p>The discs at each instant (first member): grey dots, and a vector (length 0.25 m per m/s) for "
                 "every disc faster than 1 m/s, the benchmark's picture of where the solid flows fast.</p>"
                 + embed(figs_dir, "fast_particles.png", fast))
        md += ["![fast particles](report/fast_particles.png)", ""]
    descent = descent_figure(results)
    if descent:
        body += ("<p>The flow pattern without an absolute speed: the downward speed at the walls over the centre "
                 "line's, row by row (one line per DEM member; 1: the wall layer descends with the core, mass flow; "
                 "0: it rests, funnel flow; gaps where the centre line does not descend).</p>"
                 + embed(figs_dir, "descent_ratio.png", descent))
        md += ["![descent ratio](report/descent_ratio.png)", ""]
    cols = ["stage", "quantity", "value"]
    return ("Discharge: flow rate, flow channel and effective transition", body + html_table(cols, rows),
            md + md_table(cols, rows))


def all_scalars_section(results):
    rows = [(r.stage, k, fmt(r.scalars[k], r.units.get(k, ""))) for r in results for k in sorted(r.scalars)
            if not k.endswith(("_p05", "_p95", "_std"))]
    return ("All scalar results", html_table(["stage", "name", "value"], rows), [])


STYLE = ("body{font-family:sans-serif;max-width:1200px;margin:2em auto}table{border-collapse:collapse}"
         "td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}img{max-width:100%}"
         "tr.pass td:last-child{background:#d8f0d8}tr.fail td:last-child{background:#f6d0d0}"
         "tr.undecided td:last-child{background:#f3ecc8}")


def write_atomically(path, content):
    tmp = os.path.join(os.path.dirname(path), "." + os.path.basename(path) + ".partial")
    with open(tmp, "w") as f:
        f.write(content)
    os.replace(tmp, path)


def write_pages(out, head, sections, title="silo validation report"):
    body = "".join(f"<h2>{html.escape(t)}</h2>{b}" for t, b, _ in sections)
    write_atomically(os.path.join(out, "report.html"),
                     f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
                     f"<style>{STYLE}</style></head><body><h1>{html.escape(title)}</h1><p>{head}</p>{body}"
                     "</body></html>")
    lines = [f"# {title}", "", head, ""]
    for t, _, m in sections:
        if m:
            lines += [f"## {t}", ""] + m + [""]
    write_atomically(os.path.join(out, "summary.md"), "\n".join(lines))


def parse_args():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--profile", default="")
    ap.add_argument("--total-seconds", type=float, default=float("nan"))
    ap.add_argument("--consistency", default="", help="consistency.h5 written by silo pipeline")
    ap.add_argument("--validation", default="same_material", choices=["same_material", "reproduction"])
    ap.add_argument("--silo", default="", help="the silo that ran the pipeline, e.g. 'silo 0.1.0, commit 1a2b3c4'")
    ap.add_argument("--reused", action="append", default=[],
                    help="a stage whose result the pipeline took from its cache (repeatable)")
    ap.add_argument("--accuracy", default="", help="the profile's [profile_accuracy] file (bench/profile_trade.py)")
    ap.add_argument("stages", nargs="+")
    return ap.parse_args()


def main():
    a = parse_args()
    results = [Result(*s.split("=", 1)) for s in a.stages]
    figs_dir = os.path.join(a.out, "report")
    os.makedirs(figs_dir, exist_ok=True)
    consistency = read_consistency(a.consistency) if a.consistency else None
    cal = calibration_rows(results)
    sections = [
        verdict_section(consistency if a.validation == "same_material" else None, cal, results),
        consistency_section(consistency, a.validation, figs_dir) if consistency is not None else None,
        cost_section(results, a.reused, a.total_seconds),
        accuracy_section(a.accuracy, a.profile) if a.accuracy else None,
        profile_section(results, "filled", "Wall pressures after filling", figs_dir),
        profile_section(results, "discharge", "Wall pressures during discharge", figs_dir),
        instants_section(results, figs_dir),
        hopper_section(results, figs_dir),
        surface_section(results, figs_dir),
        scalar_section(results, janssen_names(results), "Lateral pressure ratio and wall friction (Janssen fits)",
                       ["stage", "quantity", "value", "std. error"]),
        equilibrium_section(results),
        series_section(results, figs_dir),
        calibration_section(cal) if cal else None,
        discharge_section(results, figs_dir),
        all_scalars_section(results),
    ]
    prov = results[0].prov
    run_by = a.silo or f"silo {prov.get('version', '?')}, commit {prov.get('git_commit', '?')}"
    reused = f"; reused from the cache: {', '.join(a.reused)}" if a.reused else ""
    write_pages(a.out, f"{html.escape(run_by)}, profile {html.escape(a.profile)}{html.escape(reused)}",
                [s for s in sections if s is not None])
    return 0


def equilibrium_section(results):
    rows = [(r.stage, fmt(r.scalars["equilibrium_error"])) for r in results if "equilibrium_error" in r.scalars]
    if not rows:
        return None
    cols = ["stage", "relative error"]
    return ("Vertical equilibrium (|weight - base - wall| / weight)", html_table(cols, rows), md_table(cols, rows))


if __name__ == "__main__":
    sys.exit(main())
