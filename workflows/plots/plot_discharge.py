"""Plots of a DEM discharge result (issue 4): velocity fields at each instant with the flow
channel and the effective transition drawn, wall pressure profiles at each instant (with the
ensemble band when the result is an ensemble), and flow rate against time.

usage: plot_discharge.py RESULT.h5 OUT_PREFIX
writes OUT_PREFIX_velocity.png, OUT_PREFIX_pressure.png, OUT_PREFIX_flow_rate.png
"""
import sys
import textwrap

import h5py
import matplotlib
import matplotlib.colors

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def instant_key(name):
    return float(name[2:])


def fields_root(h):
    if "fields/velocity" in h:
        return h["fields"]
    if "members/0/fields/velocity" in h:  # an ensemble: the fields of its first member
        return h["members/0/fields"]
    return None


def plot_velocity(h, out):
    f = fields_root(h)
    if f is None:
        return False
    names = sorted(f["velocity"].keys(), key=instant_key)
    g0 = f["velocity"][names[0]]
    zmax = float(np.max(g0["z"][()])) + float(g0.attrs["cell_m"])
    wid = float(g0.attrs.get("silo_width_m", np.ptp(g0["x"][()]) + float(g0.attrs["cell_m"])))
    aspect = zmax / wid
    fig_h = 7.0
    panel_w = max(1.6, (fig_h - 1.5) / aspect)
    # At least 7 inches wide, so that a single panel keeps its title, legend and colour bar.
    fig_w = max(7.0, len(names) * panel_w + 2.2)
    fig, axes = plt.subplots(1, len(names), figsize=(fig_w, fig_h), sharey=True, squeeze=False)
    grid_w = min(len(names) * panel_w, fig_w - 2.2)
    left = 0.8 / fig_w
    fig.subplots_adjust(left=left, right=left + grid_w / fig_w, bottom=0.12, top=0.85, wspace=0.08)
    vmax = max(float(np.nanmax(f["velocity"][n]["speed"][()])) for n in names) or 1.0
    # Slow fields (a jam, a creeping heap) in mm/s, so that the colour bar needs no exponent.
    vscale, vunit = (1e3, "mm/s") if vmax < 0.05 else (1.0, "m/s")
    # Logarithmic colours from a tenth of the flowing criterion: the criterion (a few cm/s) is
    # then mid-scale, and slow but flowing cells do not look as stagnant as they would on a
    # linear scale set by the jet at the outlet.
    v_crit = float(f["flow_channel"][names[0]].attrs["flowing_speed_m_s"])
    lo = min(0.1 * v_crit, 0.01 * vmax) * vscale
    norm = matplotlib.colors.LogNorm(vmin=lo, vmax=max(vmax * vscale, 10 * lo))
    for ax, n in zip(axes[0], names):
        g = f["velocity"][n]
        x, z, vx, vz, sp, cnt = (g[k][()] for k in ("x", "z", "vx", "vz", "speed", "samples"))
        cell = float(g.attrs["cell_m"])
        sp = np.where(cnt > 0, sp, np.nan) * vscale
        ext = [x.min() - cell / 2, x.max() + cell / 2, z.min() - cell / 2, z.max() + cell / 2]
        ax.set_facecolor("0.85")
        im = ax.imshow(np.maximum(sp, norm.vmin), origin="lower", extent=ext, cmap="viridis", norm=norm,
                       aspect="auto")
        step = max(1, x.shape[1] // 8)
        occ = cnt > 0  # arrows only where there are discs
        vx, vz = np.where(occ, vx, np.nan), np.where(occ, vz, np.nan)
        ax.quiver(x[::step, ::step], z[::step, ::step], vx[::step, ::step], vz[::step, ::step],
                  color="white", scale=vmax * 12, width=0.006)
        ch = f["flow_channel"][n]
        fz, xl, xr, fl = ch["z"][()], ch["x_left"][()], ch["x_right"][()], ch["flowing"][()]
        # Rows without flow on the centre line break the boundary line (no line across them).
        m = fl > 0
        ax.plot(np.where(m, xl, np.nan), fz, "r-", lw=1.5, label="flow-channel boundary")
        ax.plot(np.where(m, xr, np.nan), fz, "r-", lw=1.5)
        th = float(ch.attrs["transition_height_m"])
        w, ht, b = (float(g.attrs.get(k, 0.0)) for k in ("silo_width_m", "hopper_height_m", "outlet_width_m"))
        # The effective transition: where the channel boundary meets the wall (the vertical wall,
        # or in a hopper the inclined wall). Drawn as markers on both walls at that height, with a
        # dashed line across, so that 0 m (mass flow: the channel meets the wall at the outlet) is
        # visible on the lower edge of the panel too.
        if np.isfinite(th):
            if ht > 0 and th < ht:
                xw = b / 2 + (w - b) / 2 * th / ht
            else:
                xw = w / 2 if w > 0 else wid / 2
            # In a hopper a transition at the outlet is mass flow; over a flat base it says only
            # that the flowing zone reaches the walls (within a cell) in the lowest row.
            tag = " (mass flow)" if ht > 0 and th <= cell / 2 + 1e-9 else ""
            ax.plot([-xw, xw], [th, th], color="orange", ls="--", lw=1.5, clip_on=False)
            ax.plot([-xw, xw], [th, th], "o", color="orange", ms=7, mec="k", clip_on=False, zorder=5,
                    label="effective transition (where the channel meets the wall)")
            trans = f"transition {th:.1f} m{tag}"
        else:
            trans = "no transition"
        if w > 0:  # the silo outline: vertical walls, hopper or flat base with the opening
            ax.plot([-w / 2, -w / 2], [ht, zmax], "k-", lw=1.5)
            ax.plot([w / 2, w / 2], [ht, zmax], "k-", lw=1.5)
            if ht > 0:
                ax.plot([-w / 2, -b / 2], [ht, 0], "k-", lw=1.5)
                ax.plot([w / 2, b / 2], [ht, 0], "k-", lw=1.5)
            else:
                ax.plot([-w / 2, -b / 2], [0, 0], "k-", lw=1.5)
                ax.plot([b / 2, w / 2], [0, 0], "k-", lw=1.5)
        ax.set_title(f"t = {instant_key(n):g} s\n{trans}", fontsize=9)
        if len(names) > 1 and ax is not axes[0][0]:
            ax.tick_params(labelleft=False)
        ax.set_xlabel("x (m)")
        ax.set_xlim(-wid / 2 - 0.05 * wid, wid / 2 + 0.05 * wid)
        ax.set_ylim(0, zmax)
    axes[0][0].set_ylabel("z above the outlet (m)")
    v = float(f["flow_channel"][names[0]].attrs["flowing_speed_m_s"])
    cell = float(f["velocity"][names[0]].attrs["cell_m"])
    who = ""
    if "ensemble_members" in h.attrs:
        who = " (ensemble: member 0 only)"
    if "fields/arch/x" in h:  # a jam: the arch that holds the outlet, on the last panel
        ax = axes[0][-1]
        for x, y, d in zip(h["fields/arch/x"][()], h["fields/arch/y"][()], h["fields/arch/d"][()]):
            ax.add_patch(plt.Circle((x, y), d / 2, fc="none", ec="magenta", lw=1.5, clip_on=False))
        ax.plot([], [], "o", mfc="none", mec="magenta", label=f"arch of the jam ({len(h['fields/arch/x'])} discs)")
    handles, labels = {}, []
    for a in axes[0]:
        for hd, lb in zip(*a.get_legend_handles_labels()):
            if lb not in handles:
                handles[lb] = hd
                labels.append(lb)
    if labels:
        fig.legend([handles[lb] for lb in labels], labels, loc="lower center", ncol=min(3, len(labels)), fontsize=8,
                   frameon=False)
    title = (f"mean disc speed in {cell:g} m cells, averaged over the profile window{who}; arrows: mean velocity; "
             f"red: flow-channel boundary (cells faster than {v:g} m/s); grey: no discs")
    fig.suptitle(textwrap.fill(title, width=int(fig_w * 13)), fontsize=9)
    cax = fig.add_axes([left + grid_w / fig_w + 0.25 / fig_w, 0.2, 0.22 / fig_w, 0.6])
    cb = fig.colorbar(im, cax=cax, label=f"mean speed |v| ({vunit}, log scale); red: flowing criterion")
    cb.ax.axhline(v_crit * vscale, color="r", lw=2)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return True


def hopper_mean(h, state):
    """Mean normal pressure of the two inclined walls at common heights (z sorted), or None."""
    hl, hr = f"profiles/{state}/dem_hopper_left_cg", f"profiles/{state}/dem_hopper_right_cg"
    if hl not in h or hr not in h:
        return None
    zl, pl = h[hl]["z"][()], h[hl]["normal"][()]
    zr, pr = h[hr]["z"][()], h[hr]["normal"][()]
    if zl.size < 2 or zr.size < 2:
        return None
    ol, orr = np.argsort(zl), np.argsort(zr)
    zl, pl, zr, pr = zl[ol], pl[ol], zr[orr], pr[orr]
    zz = zl[(zl >= max(zl[0], zr[0])) & (zl <= min(zl[-1], zr[-1]))]
    return zz, 0.5 * (np.interp(zz, zl, pl) + np.interp(zz, zr, pr))


def plot_pressure(h, out):
    if "profiles" not in h:
        return False
    states = ["filled"] + sorted([k for k in h["profiles"].keys() if k.startswith("t_")], key=instant_key)
    hopper = any(f"profiles/{s}/dem_hopper_left_cg" in h for s in states)
    fig, (ax, axc) = plt.subplots(1, 2, figsize=(11, 7), sharey=True)
    cmap = plt.get_cmap("viridis")
    ens = "ensemble_members" in h.attrs
    n_t = max(1, len(states) - 1)
    tops = []  # heights of the loaded parts of the plotted profiles

    def note_top(z, p):
        if p.size and np.nanmax(p) > 0:
            tops.append(float(np.max(z[p > 0.01 * np.nanmax(p)])))

    hopper_filled = None
    for i, s in enumerate(states):
        gp = f"profiles/{s}/dem_mean_cg"
        col = "k" if s == "filled" else cmap((i - 1) / n_t * 0.9)
        lab = "filled (t = 0, gate closed)" if s == "filled" else f"t = {instant_key(s):g} s"
        if gp in h:
            g = h[gp]
            z, p = g["z"][()], g["normal"][()] / 1e3
            note_top(z, p)
            ax.plot(p, z, color=col, lw=2.0 if s == "filled" else 1.2, label=lab)
            if "normal_p05" in g and "normal_p95" in g:
                ax.fill_betweenx(z, g["normal_p05"][()] / 1e3, g["normal_p95"][()] / 1e3, color=col, alpha=0.2, lw=0)
            if s != "filled" and "normal_change" in g:
                c = g["normal_change"][()] / 1e3
                axc.plot(c, z, color=col, lw=1.2, label=lab)
                if "normal_change_p05" in g and "normal_change_p95" in g:
                    axc.fill_betweenx(z, g["normal_change_p05"][()] / 1e3, g["normal_change_p95"][()] / 1e3,
                                      color=col, alpha=0.2, lw=0)
        if hopper:  # the inclined walls, mean of both, dashed
            hm = hopper_mean(h, s)
            if hm is not None:
                zz, pm = hm
                note_top(zz, pm)
                ax.plot(pm / 1e3, zz, color=col, ls="--", lw=1.0)
                if s == "filled":
                    hopper_filled = hm
                elif hopper_filled is not None:
                    z0, p0 = hopper_filled
                    inside = (zz >= z0.min()) & (zz <= z0.max())
                    axc.plot((pm[inside] - np.interp(zz[inside], z0, p0)) / 1e3, zz[inside], color=col, ls="--",
                             lw=1.0)
    if tops:  # show the filled height, not the empty wall above it
        ax.set_ylim(0, 1.1 * max(tops))
    if hopper:
        ht = None
        for s in states:
            gp = f"fields/velocity/{s}"
            if gp in h:
                ht = float(h[gp].attrs.get("hopper_height_m", 0.0))
                break
        if "members/0/fields/velocity" in h and ht is None:
            m = h["members/0/fields/velocity"]
            ht = float(m[list(m.keys())[0]].attrs.get("hopper_height_m", 0.0))
        if ht and ht < ax.get_ylim()[1]:
            for a in (ax, axc):
                a.axhline(ht, color="0.5", lw=0.8, ls=":")
            ax.text(ax.get_xlim()[1], ht, "hopper top (geometric transition) ", va="bottom", ha="right", fontsize=7,
                    color="0.4")
        ax.plot([], [], "k--", lw=1.0, label="dashed: inclined hopper walls")
    ax.set_xlabel("wall normal pressure, mean of both walls (kPa)")
    ax.set_ylabel("z above the outlet (m)")
    band = "; shaded: 5-95% over the ensemble" if ens else ""
    ax.set_title("coarse-grained wall pressure at each instant" + band, fontsize=9)
    ax.legend(fontsize=8, loc="upper right")
    ax.grid(alpha=0.3)
    axc.axvline(0.0, color="k", lw=0.8)
    axc.set_xlabel("change from the filled state, p(t) - p(filled) (kPa)")
    axc.set_title("change from the filled state" + ("; dashed: inclined walls" if hopper else "") + band, fontsize=9)
    axc.grid(alpha=0.3)
    if axc.lines[1:]:
        axc.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return True


def plot_rate(h, out):
    if "series/discharge" not in h:
        return False
    g = h["series/discharge"]
    t, q = g["t"][()], g["flow_rate_mass"][()]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    attrs = g.attrs if "rate_window_s" in g.attrs else h.get("members/0/series/discharge", g).attrs
    win = float(attrs.get("rate_window_s", float("nan")))
    ax.plot(t, q, "b-", lw=1.2, label=f"mass through the outlet plane, rate over {win:g} s windows")
    if "flow_rate_mass_p05" in g:
        ax.fill_between(t, g["flow_rate_mass_p05"][()], g["flow_rate_mass_p95"][()], color="b", alpha=0.2, lw=0,
                        label="5-95% over the ensemble")
    if "scalars/flow_rate_mass" in h:
        qs = float(np.ravel(h["scalars/flow_rate_mass"][()])[0])
        ax.axhline(qs, color="r", ls="--", label=f"steady rate {qs:.4g} kg/s per m (10-60% of the mass out)")
    if "scalars/jammed" in h and float(np.ravel(h["scalars/jammed"][()])[0]) > 0.5 and "scalars/jam_time" in h:
        tj = float(np.ravel(h["scalars/jam_time"][()])[0])
        ax.axvline(tj, color="k", ls=":", label=f"outlet jammed at t = {tj:.3g} s")
    ax.set_xlabel("t since the gate opened (s)")
    ax.set_ylabel("mass flow rate Q (kg/s per m of silo)")
    ax.set_xlim(0, float(t.max()) if t.size else 1.0)
    ax.set_ylim(0, max(1.0, 1.1 * float(q.max())) if q.size else 1.0)
    # The same rate as bulk area (m^2/s per m): a fixed factor, 1 / (rho_s (1 - porosity filled)).
    if "flow_rate_bulk_area" in g:
        b = g["flow_rate_bulk_area"][()]
        m = q > 0.05 * (q.max() if q.size else 0)
        if m.any():
            k = float(np.median(b[m] / q[m]))
            ax2 = ax.twinx()
            lo, hi = ax.get_ylim()
            ax2.set_ylim(lo * k, hi * k)
            ax2.set_ylabel("bulk area flow rate (m$^2$/s per m, filled density)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower center")
    ax.set_title("discharge flow rate", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return True


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    with h5py.File(sys.argv[1], "r") as h:
        for kind, fn in (("velocity", plot_velocity), ("pressure", plot_pressure), ("flow_rate", plot_rate)):
            out = f"{sys.argv[2]}_{kind}.png"
            if fn(h, out):
                print("wrote", out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
