"""Checks that a DEM discharge result holds every quantity of the "What every run reports"
list of docs/benchmark.md, for the filled state and at each reported instant.

usage: check_discharge_result.py RESULT.h5 flat|hopper INSTANT [INSTANT ...]
Exit 0 if everything is there and finite where it must be, 1 with the list of what is missing.
"""
import sys

import h5py
import numpy as np


def main():
    path, kind, instants = sys.argv[1], sys.argv[2], sys.argv[3:]
    missing = []
    with h5py.File(path, "r") as h:
        def need(name, finite=True):
            if name not in h:
                missing.append(name)
                return
            if finite and isinstance(h[name], h5py.Dataset):
                v = np.asarray(h[name][()], dtype=float)
                if v.size == 0 or not np.all(np.isfinite(v)):
                    missing.append(name + " (empty or not finite)")

        def scalar(name):
            need("scalars/" + name)

        # A moving average over N contacts needs N contacts on the wall (in every snapshot): a
        # reduced fill (a few rows in a wide silo, or a hopper fill below the transition) has
        # fewer, and then none is written; the coarse-grained profile is always there.
        def value(name):
            v = h.get("scalars/" + name)
            return float(np.ravel(v[()])[0]) if v is not None else float("nan")

        def averages_for(suffix):
            n_ma = value("moving_average_count")
            c = min(value("wall_contacts_left" + suffix), value("wall_contacts_right" + suffix))
            if not np.isfinite(c):
                missing.append("scalars/wall_contacts_left" + suffix)
            return ("cg", "moving_average") if c >= 1.5 * n_ma else ("cg",)

        averages = averages_for("")
        walls_loaded = len(averages) == 2
        # Filled state (exercise 1 list).
        f = "profiles/filled/"
        for wall in ("left", "right", "mean"):
            for kind_ in averages:
                for q in ("z", "normal", "shear"):
                    need(f"{f}dem_{wall}_{kind_}/{q}")
        need(f + "surface/x")
        need(f + "surface/z")
        need(f + "dem_mean_cg/friction_ratio")
        need(f + "dem_mean_cg/lateral_ratio")
        for s in ("bulk_unit_weight", "porosity", "repose_angle_deg", "surface_height_mean", "wall_friction_left",
                  "wall_friction_right", "wall_friction_global", "lateral_pressure_ratio", "base_to_wall_force_ratio",
                  "asymmetry", "equilibrium_error", "weight", "base_force", "wall_vertical_force"):
            scalar(s)
        # Discharge: flow rate against time, porosity and repose against time, zones, transition.
        d = "series/discharge/"
        for q in ("t", "passed_mass", "flow_rate_mass", "flow_rate_solid_area", "flow_rate_bulk_area", "porosity",
                  "repose_deg", "flowing_fraction", "flowing_area", "stagnant_area"):
            need(d + q)
        need(d + "transition_height", finite=False)
        for s in ("flow_rate_mass", "flow_rate_solid_area", "flow_rate_bulk_area", "discharge_count_balance", "jammed"):
            scalar(s)
        if "scalars/discharge_count_balance" in h and float(np.ravel(h["scalars/discharge_count_balance"][()])[0]) != 0:
            missing.append("discharge_count_balance is not 0")
        for t in instants:
            lab = "t_" + t
            key = "t" + t.replace(".", "p")
            g = f"profiles/{lab}/"
            averages = averages_for("_" + key)
            for wall in ("left", "right", "mean"):
                for q in ("z", "normal", "shear"):
                    for kind_ in averages:
                        need(f"{g}dem_{wall}_{kind_}/{q}")
                need(f"{g}dem_{wall}_cg/normal_change")
            need(g + "dem_mean_cg/friction_ratio")
            need(g + "surface/z")
            v = f"fields/velocity/{lab}/"
            for q in ("x", "z", "vx", "vz", "speed", "zone"):
                need(v + q)
            c = f"fields/flow_channel/{lab}/"
            for q in ("z", "x_left", "x_right"):
                need(c + q)
            if c.rstrip("/") in h and "transition_height_m" not in h[c.rstrip("/")].attrs:
                missing.append(c + "@transition_height_m")
            for s in ("flow_rate_mass", "flow_rate_bulk_area", "porosity", "repose_angle_deg", "flowing_fraction",
                      "stagnant_fraction", "flowing_area", "stagnant_area", "mean_pressure_change", "pressure_ratio",
                      "wall_friction_global", "asymmetry"):
                scalar(f"{s}_{key}")
            if "scalars/transition_height_" + key not in h:
                missing.append("scalars/transition_height_" + key)
            if kind == "hopper":
                need(f"{g}dem_hopper_left_cg/normal")
                need(f"{g}dem_hopper_right_cg/normal")
                scalar("hopper_mean_pressure_" + key)
                scalar("hopper_transition_pressure_" + key)
        if kind == "hopper":
            need(f + "dem_hopper_left_cg/normal")
            need(f + "dem_hopper_right_cg/normal")
            scalar("hopper_mean_pressure")
            scalar("hopper_transition_pressure")
            scalar("vertical_wall_transition_pressure")
    if missing:
        print(f"{path}: missing or not finite:\n  " + "\n  ".join(missing))
        return 1
    note = "" if walls_loaded else "; fewer wall contacts than a moving-average window: none expected"
    print(f"{path}: every reported quantity is present ({len(instants)} instants, {kind}{note})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
