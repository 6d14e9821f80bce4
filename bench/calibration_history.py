#!/usr/bin/env python3
"""Convergence history of a calibration from its evaluation cache (JSON lines, in run order).

Usage: calibration_history.py CACHE.jsonl [TARGET=VALUE ...]
Groups consecutive runs of the same point and model (the K seeds of a point), prints one
markdown row per point: model (its plan's tests), parameters, seed means of the outputs named
by the targets, and the running count of DEM runs. The objective is sum((mean - target)/1)^2
over the targets the point's model measures (angles in degrees, scale 1 as in the scene).
"""
import json
import sys


def outputs_of(identity):
    """Output names of a virtual-lab model, from the plan in its identity string."""
    plan = identity.split("plan {", 1)[1]
    names = []
    if "biaxial[]" not in plan:
        names += ["phi_i", "phi_cs", "psi", "poisson"]
        stresses = plan.split("biaxial[", 1)[1].split("]", 1)[0].strip(",").split(",")
        if len(stresses) >= 3:
            names += ["janbu_number", "janbu_exponent"]
    if " oedometer=0 " not in plan:
        names.append("k0")
        if " density_at=" in plan:  # the bulk density output (plans since dem-lab/3)
            names.append("density")
    if "wall[]" not in plan:
        names += ["phi_w", "phi_w_peak"]
    if "heap=true" in plan:
        names.append("phi_r")
    return names + ["inertial_number"]


def tests_of(identity):
    plan = identity.split("plan {", 1)[1]
    t = []
    if "biaxial[]" not in plan:
        t.append("biaxial")
    if " oedometer=0 " not in plan:
        t.append("oedometer")
    if "wall[]" not in plan:
        t.append("wall")
    if "heap=true" in plan:
        t.append("heap")
    return "+".join(t)


def main():
    rows = [json.loads(line) for line in open(sys.argv[1]) if line.strip()]
    targets = dict((a.split("=")[0], float(a.split("=")[1])) for a in sys.argv[2:])
    points = []
    for r in rows:
        key = (r["identity"], tuple(r["parameters"]))
        if points and points[-1][0] == key:
            points[-1][1].append(r)
        else:
            points.append((key, [r]))
    print("| point | tests | mu | mu_w | mu_r | k_n | outputs (seed mean; per seed) | objective | DEM runs |")
    print("|---|---|---|---|---|---|---|---|---|")
    runs = 0
    for i, ((ident, p), rs) in enumerate(points):
        names = outputs_of(ident)
        runs += len(rs)
        cells, obj = [], 0.0
        for n in names:
            if n not in targets:
                continue
            j = names.index(n)
            vals = [r["outputs"][j] for r in rs]
            mean = sum(vals) / len(vals)
            obj += (mean - targets[n]) ** 2
            cells.append("%s %.1f (%s)" % (n, mean, ", ".join("%.1f" % v for v in vals)))
        print("| %d | %s | %.3g | %.3g | %.3g | %.3g | %s | %.2f | %d |" % (
            i, tests_of(ident), p[0], p[1], p[2], p[3], "; ".join(cells), obj, runs))


if __name__ == "__main__":
    main()
