"""Report of a pipeline of pipelines (pipeline.parts, e.g. data/pipelines/benchmark.toml): one
verdict table over every part, a table of the parts with links to their own reports, and the
scale comparison of two geometrically similar parts (exercises 1A and 1B) in dimensionless form.
Every number comes from the parts' result files; the verdicts are theirs.

Usage: python3 benchmark_report.py --out DIR [--profile P] [--total-seconds S] [--silo TEXT]
                                   [--scale-pair NAME]x2 [--failed NAME]... NAME=PART_DIR ...
"""
import argparse
import glob
import html
import os
import sys
import tomllib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report  # noqa: E402  (workflows/plots/report.py, written beside this script)
from report import fmt, html_table, md_table, np, plt, verdict_class  # noqa: E402

class PartResults:
    """The stage results and the consistency file of one part's output folder."""

    def __init__(self, name, folder):
        self.name, self.folder = name, folder
        self.results = [report.Result(os.path.splitext(os.path.basename(p))[0], p)
                        for p in sorted(glob.glob(os.path.join(folder, "*.h5")))
                        if os.path.basename(p) != "consistency.h5"]
        path = os.path.join(folder, "consistency.h5")
        self.consistency = report.read_consistency(path) if os.path.exists(path) else None
        self.same_material = self.consistency is not None and self.consistency_is_same_material(path)

    @staticmethod
    def consistency_is_same_material(path):
        with report.h5py.File(path, "r") as f:
            return int(f["consistency"].attrs.get("same_material", 0)) == 1

    def stage(self, name):
        return next((r for r in self.results if r.stage == name), None)

    def verdicts(self):
        cal = report.calibration_rows(self.results)
        return report.verdict_rows(self.consistency if self.same_material else None, cal, self.results)


def effective_scene(result):
    """The stage's scene with its defaults (/scene/effective, docs/results.md) as a dict."""
    with report.h5py.File(result.path, "r") as f:
        text = report.text(f["scene/effective"][()]) if "scene/effective" in f else ""
    return tomllib.loads(text) if text else {}


def dem_unit_weight(result):
    return result.scalars.get("bulk_unit_weight", float("nan"))


def fem_unit_weight(result):
    return result.scalars.get("unit_weight", float("nan"))  # the gamma the FEM ran with


def silo_width(result):
    return effective_scene(result).get("geometry", {}).get("width", float("nan"))


def scale_curves(part):
    """(label, z/W, p/(gamma W), band low, band high) of a part's DEM fill (both walls' mean over
    the ensemble) and of each of its FEM fills, gamma being each model's own unit weight."""
    curves = []
    dem = part.stage("dem_fill")
    if dem is not None and ("filled", "dem_mean_cg") in dem.profiles:
        p, w, gamma = dem.profiles[("filled", "dem_mean_cg")], silo_width(dem), dem_unit_weight(dem)
        k = 1.0 / (gamma * w)
        lo, hi = (p["normal_p05"] * k, p["normal_p95"] * k) if "normal_p05" in p else (None, None)
        curves.append((f"{part.name} DEM", p["z"] / w, p["normal"] * k, lo, hi))
    for r in part.results:
        if r.stage.startswith("fem_fill") and ("filled", "fem_right") in r.profiles:
            p, w, gamma = r.profiles[("filled", "fem_right")], silo_width(r), fem_unit_weight(r)
            curves.append((f"{part.name} {r.stage}", p["z"] / w, p["normal"] / (gamma * w), None, None))
    return curves


def scale_figure(pair):
    # One pressure scale for both panels, so that the DEM and the FEM read side by side.
    fig, axes = plt.subplots(1, 2, figsize=(12, 7), sharex=True, sharey=True)
    styles = {0: "-", 1: "--"}
    for i, part in enumerate(pair):
        for label, zw, pn, lo, hi in scale_curves(part):
            ax = axes[0] if "DEM" in label else axes[1]
            line, = ax.plot(pn, zw, ls=styles[i], lw=2.0 if "DEM" in label else 1.4, label=label)
            if lo is not None:
                ax.fill_betweenx(zw, lo, hi, color=line.get_color(), alpha=0.2, label=label + ": 5-95% band")
    axes[0].set_title("DEM filling")
    axes[1].set_title("FEM filling")
    for ax in axes:
        ax.set_xlabel("wall normal pressure / (unit weight x width), p/(gamma W) (-)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
        ax.set_xlim(left=0)
    axes[0].set_ylabel("height above the base / width, z/W (-)")
    fig.tight_layout()
    return report.png(fig)


def scale_rows(pair):
    """p/(gamma W) at homologous heights z/W of each curve: a scale-free solid gives equal values."""
    heights = (0.5, 1.0, 2.0, 3.0)
    rows = []
    for part in pair:
        for label, zw, pn, _lo, _hi in scale_curves(part):
            order = np.argsort(zw)
            rows.append((label,) + tuple(fmt(float(np.interp(h, zw[order], pn[order]))) for h in heights))
    return ["curve"] + [f"p/(gamma W) at z/W = {h:g}" for h in heights], rows


def verdict_section(parts, failed):
    rows = []
    for part in parts:
        if part.name in failed:
            rows.append((part.name, "the part ran to its end", "failed (its log: " + part.name + "/logs)", "ran", "NO"))
        for check, measured, target, verdict in part.verdicts():
            rows.append((part.name, check, measured, target, verdict))
    counts = {k: sum(verdict_class(r[4]) == k for r in rows) for k in ("pass", "fail", "undecided")}
    cols = ["part", "check", "measured", "target or reference", "verdict"]
    lead = f"{counts['pass']} passed, {counts['fail']} failed, {counts['undecided']} undecided."
    body = (f"<p>{lead}</p><table><tr>" + "".join(f"<th>{c}</th>" for c in cols) + "</tr>"
            + "".join(f"<tr class='{verdict_class(r[4])}'>" + "".join(f"<td>{html.escape(x)}</td>" for x in r)
                      + "</tr>" for r in rows) + "</table>")
    return ("Verdicts", body, [lead, ""] + md_table(cols, rows))


def parts_section(parts, failed):
    rows, html_rows = [], []
    for part in parts:
        stages = ", ".join(r.stage for r in part.results) or "none"
        headline = part.consistency["verdict"] if part.consistency else "no FEM-DEM comparison"
        if not part.same_material and part.consistency:
            headline = "reproduction (two materials): compared, not checked"
        status = "FAILED" if part.name in failed else "done"
        time = sum(r.wall_time for r in part.results if np.isfinite(r.wall_time))
        cells = (part.name, status, stages, headline, fmt(time, "s"))
        rows.append(cells)
        # A part that failed before its report has its logs, not a report, to show.
        target = "report.html" if os.path.exists(os.path.join(part.folder, "report.html")) else "logs/"
        link = f"<a href='{html.escape(part.name)}/{target}'>{html.escape(part.name)}</a>"
        html_rows.append("<tr>" + f"<td>{link}</td>" + "".join(f"<td>{html.escape(c)}</td>" for c in cells[1:]) + "</tr>")
    cols = ["part", "status", "stages", "FEM against DEM after filling", "stage time (sum)"]
    body = ("<table><tr>" + "".join(f"<th>{c}</th>" for c in cols) + "</tr>" + "".join(html_rows) + "</table>"
            "<p>Each part's own report (its figures: profiles, discharge instants, time series, flow fields) is "
            "linked from its name.</p>")
    return ("Parts", body, md_table(cols, rows) + ["", "Each part's report: <part>/report.html"])


def scale_section(pair, figs_dir):
    if any(not scale_curves(p) for p in pair):
        return None
    img = scale_figure(pair)
    cols, rows = scale_rows(pair)
    note = (f"<p>{html.escape(pair[0].name)} and {html.escape(pair[1].name)} are geometrically similar silos. "
            "Plane Janssen theory depends on z/W alone, so a scale-free solid gives the same p/(gamma W) at the same "
            "z/W in both; the departures measure the scale effect (the DEM's d/W and contact stiffness against "
            "the weight, the FEM's stress-dependent Janbu stiffness). gamma is each model's own unit weight (the "
            "DEM's measured bulk unit weight, the FEM's own unit_weight).</p>")
    return ("Scale effect: " + " against ".join(p.name for p in pair),
            note + report.embed(figs_dir, "scale_effect.png", img) + html_table(cols, rows),
            ["![scale effect](report/scale_effect.png)", ""] + md_table(cols, rows))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--profile", default="")
    ap.add_argument("--total-seconds", type=float, default=float("nan"))
    ap.add_argument("--silo", default="")
    ap.add_argument("--scale-pair", action="append", default=[])
    ap.add_argument("--failed", action="append", default=[])
    ap.add_argument("parts", nargs="+")
    a = ap.parse_args()
    parts = [PartResults(*p.split("=", 1)) for p in a.parts]
    figs_dir = os.path.join(a.out, "report")
    os.makedirs(figs_dir, exist_ok=True)
    by_name = {p.name: p for p in parts}
    pair = [by_name[n] for n in a.scale_pair if n in by_name]
    sections = [verdict_section(parts, a.failed), parts_section(parts, a.failed),
                scale_section(pair, figs_dir) if len(pair) == 2 else None]
    head = f"{html.escape(a.silo)}, profile {html.escape(a.profile)}, total {fmt(a.total_seconds, 's')}"
    report.write_pages(a.out, head, [s for s in sections if s is not None], title="silo benchmark report")
    return 0


if __name__ == "__main__":
    sys.exit(main())
