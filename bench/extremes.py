#!/usr/bin/env python3
"""Extremes suite (issue 9): runs small scenes of every engine at the bounds of their
parameters and just outside, and classifies each run:

  sound    the run finished and its own checks pass (equilibrium, overlap, convergence, finite
           and non-negative pressures);
  refused  the run stopped with exit status 2 (or 1 at a run-time limit) and a message naming the
           parameter and its limit;
  failed   anything else (a crash, a hang past the time limit, exit 1 without a named limit, a
           run that finished but fails its checks, or a value outside the range that was not
           refused). A failed entry is a bug.

Engines: analytic, dem (filling), dem_discharge, lab (the DEM virtual tests, one test per case
through build/bench/extremes_lab, since the lab has no scene keys), fem (filling), fem_discharge,
calibration (targets outside the reachable set, on the disc surrogate).

Usage:
  /usr/bin/python3 bench/extremes.py --silo build/bin/silo [--lab build/bench/extremes_lab]
      [--reduced] [--only dem_discharge,lab] [--out bench/extremes_report.md]
The default suite runs every case; --reduced a subset for the test suite. Exit status 1 if any
case failed.
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def scene(rel):
    return os.path.join(ROOT, "data", rel)


# (engine, base scene, label, overrides, key that a refusal must name, in reduced suite)
CASES = []
# FEM discharge cases whose flow regime Jenike's criterion decides: label -> mass flow expected.
EXPECT_MASS_FLOW = {}


def case(engine, base, label, overrides, key, reduced=False):
    CASES.append((engine, base, label, overrides, key, reduced))


# --- analytic theories -------------------------------------------------------------------
EX2 = "exercises/ex2_analytic.toml"
EX3 = "exercises/ex3_analytic.toml"
for phi in (5.0, 60.0, 89.9):
    case("analytic", EX2, f"phi_i = {phi} deg", [f"solid.phi_i={phi}", "solid.phi_w=4.0"], "solid.phi_i", phi == 5.0)
for phi in (0.0, 90.0):
    case("analytic", EX2, f"phi_i = {phi} deg (outside)", [f"solid.phi_i={phi}"], "solid.phi_i", phi == 90.0)
case("analytic", EX2, "phi_w = 0 (smooth wall: hydrostatic limit)", ["solid.phi_w=0.0"], "solid.phi_w", True)
case("analytic", EX2, "phi_w = 89.9 deg", ["solid.phi_w=89.9", "analytic.discharge=false"], "solid.phi_w")
case("analytic", EX2, "phi_w = 90 deg (outside)", ["solid.phi_w=90.0"], "solid.phi_w")
case("analytic", EX2, "K = 1e-6", ["solid.k=1e-6"], "solid.k")
case("analytic", EX2, "K = 10", ["solid.k=10.0"], "solid.k")
case("analytic", EX2, "K = 0 (outside)", ["solid.k=0.0"], "solid.k", True)
for w, h, fill in ((0.01, 0.05, 0.05), (1000.0, 5000.0, 5000.0)):
    case("analytic", EX2, f"tiny/huge silo W = {w} m", [f"geometry.width={w}", f"geometry.height={h}",
                                                          f"solid.fill_height={fill}", "geometry.outlet_width=0.0"],
         "geometry.width", w == 0.01)
case("analytic", EX2, "W = 0 (outside)", ["geometry.width=0.0"], "geometry.width")
case("analytic", EX2, "W = 1001 m (outside)", ["geometry.width=1001.0"], "geometry.width")
for beta in (5.0, 14.04, 30.0, 45.0, 60.0):
    # Half-angle beta from (W - B)/2 / h_t with W = 5, B = 1: h_t = 2 / tan(beta).
    ht = 2.0 / math.tan(math.radians(beta))
    case("analytic", EX3, f"hopper half-angle {beta} deg", [f"geometry.hopper_height={ht:.6f}",
                                                            f"geometry.height={ht + 12:.6f}",
                                                            f"solid.fill_height={ht + 11:.6f}"],
         "geometry.hopper_height", beta in (5.0, 60.0))
case("analytic", EX3, "hopper wall rougher than solid (outside)", ["solid.phi_w=40.0"], "solid.phi_w")
case("analytic", EX2, "3 profile points", ["analytic.points=3"], "analytic.points")
case("analytic", EX2, "2 profile points (outside)", ["analytic.points=2"], "analytic.points")


# --- DEM filling ---------------------------------------------------------------------------
DEMB = "extremes/dem_base.toml"


def stiffness(kn):
    return [f"dem.contact.pp.kn={kn:g}", f"dem.contact.pp.ks={kn / 10:g}",
            f"dem.contact.pw.kn={1.5 * kn:g}", f"dem.contact.pw.ks={0.15 * kn:g}"]


for kn, reduced in ((1e3, True), (1e4, False), (1e8, False), (1e10, False)):
    # Stiffer contacts take proportionally more steps (dt ~ 1/sqrt(K_n)); fewer rods keep the
    # stiffest case within the suite's time.
    extra = ["dem.settle.max_time=1.5"] if kn >= 1e8 else []
    if kn >= 1e10:
        # Averaged over longer than the rattle of a rod (see run_dem.cpp), so that the check
        # does not catch rods in flight.
        extra += ["dem.particles.count=40", "geometry.height=0.15", "dem.probes.average_samples=100",
                  "dem.probes.average_periods=10"]
    case("dem", DEMB, f"K_n = {kn:g} N/m/m (time step follows)", stiffness(kn) + extra, "dem.", reduced)
case("dem", DEMB, "time-step fraction 0.3 (the limit)", ["dem.time_step.fraction=0.3"], "dem.time_step.fraction")
case("dem", DEMB, "time-step fraction 0.31 (outside)", ["dem.time_step.fraction=0.31"], "dem.time_step.fraction", True)
case("dem", DEMB, "time step 2x critical (outside)", ["dem.time_step.dt=1e-3"], "dem.time_step")
case("dem", DEMB, "friction 0 (pp and pw)", ["dem.contact.pp.mu=0.0", "dem.contact.pw.mu=0.0"], "dem.contact")
case("dem", DEMB, "friction 10 (pp and pw)", ["dem.contact.pp.mu=10.0", "dem.contact.pw.mu=10.0"], "dem.contact")
case("dem", DEMB, "friction 10.5 (outside)", ["dem.contact.pp.mu=10.5"], "dem.contact.pp.mu")
case("dem", DEMB, "restitution 0.01", ["dem.contact.pp.restitution=0.01", "dem.contact.pw.restitution=0.01"], "restitution")
case("dem", DEMB, "restitution 1 (no damping)", ["dem.contact.pp.restitution=1.0", "dem.contact.pw.restitution=1.0",
                                                 "dem.settle.max_time=1.0"], "restitution")
case("dem", DEMB, "restitution 0 (outside)", ["dem.contact.pp.restitution=0.0"], "dem.contact.pp.restitution")
case("dem", DEMB, "CoV 0 (monodisperse)", ["dem.particles.cov=0.0"], "dem.particles.cov")
case("dem", DEMB, "CoV 50%", ["dem.particles.cov=0.5"], "dem.particles.cov")
case("dem", DEMB, "CoV 51% (outside)", ["dem.particles.cov=0.51"], "dem.particles.cov")
for d in (1e-4, 1.0):
    # The whole scene scales with d: silo 10 d x 30 d, stiffness proportional to d (so that
    # overlaps stay the same fraction of d under the column's weight), times with sqrt(d/g).
    case("dem", DEMB, f"diameter {d:g} m (scene scaled with d)",
         [f"dem.particles.diameter={d:g}", f"geometry.width={10 * d:g}", f"geometry.height={30 * d:g}",
          f"dem.fill.band_height={4 * d:g}", f"dem.fill.inlet_speed={math.sqrt(9.81 * 30 * d):g}"]
         + stiffness(1e8 * d) +
         [f"dem.settle.max_time={60 * math.sqrt(d / 9.81):g}", f"dem.settle.min_time={5 * math.sqrt(d / 9.81):g}",
          f"dem.settle.check_interval={0.5 * math.sqrt(d / 9.81):g}"],
         "dem.particles.diameter")
case("dem", DEMB, "diameter 0 (outside)", ["dem.particles.diameter=0.0"], "dem.particles.diameter")

# --- FEM filling ---------------------------------------------------------------------------
FEMB = "extremes/fem_base.toml"
case("fem", FEMB, "nu = 0.499 (nearly incompressible)", ["fem.material.poisson=0.499"], "fem.material.poisson", True)
case("fem", FEMB, "nu = 0", ["fem.material.poisson=0.0"], "fem.material.poisson")
case("fem", FEMB, "nu = 0.5 (outside)", ["fem.material.poisson=0.5"], "fem.material.poisson")
for phi in (5.0, 60.0):
    case("fem", FEMB, f"phi = {phi} deg", [f"solid.phi_i={phi}", f"solid.phi_w={min(18.0, phi - 1):g}",
                                           f"solid.phi_r={min(35.0, phi):g}"], "solid.phi_i", phi == 5.0)
case("fem", FEMB, "Janbu floor 1 Pa (stresses near zero)", ["fem.material.sigma3_floor=1.0"], "fem.material.sigma3_floor")
case("fem", FEMB, "Janbu floor 0 (outside)", ["fem.material.sigma3_floor=0.0"], "fem.material.sigma3_floor")
for e in (1e4, 1e7, 1e10):
    case("fem", FEMB, f"linear E = {e:g} Pa", ["fem.material.elasticity=linear", f"fem.material.young={e:g}"],
         "fem.material.young", e == 1e4)
for n in (1, 1000):
    case("fem", FEMB, f"{n} layer(s)", ["fem.loading.method=layers", f"fem.loading.layers={n}"], "fem.loading.layers",
         n == 1)
case("fem", FEMB, "0 layers (outside)", ["fem.loading.method=layers", "fem.loading.layers=0"], "fem.loading.layers")
case("fem", FEMB, "element aspect ratio ~20 (tall)", ["fem.mesh.nx=20", "fem.mesh.ny=8", "fem.mesh.grading=1.0"],
     "fem.mesh")
case("fem", FEMB, "element aspect ratio ~20 (flat)", ["fem.mesh.nx=1", "fem.mesh.ny=150", "fem.mesh.grading=1.0"],
     "fem.mesh")
for beta in (5.0, 14.04, 30.0, 45.0, 60.0):
    ht = 2.0 / math.tan(math.radians(beta))
    case("fem", FEMB, f"hopper half-angle {beta} deg", ["geometry.bottom=hopper", f"geometry.hopper_height={ht:.6f}",
                                                        f"geometry.height={ht + 12:.6f}",
                                                        f"solid.fill_height={ht + 11:.6f}"],
         "geometry.hopper_height", beta == 60.0)



# --- DEM discharge -------------------------------------------------------------------------
DEMD = "extremes/dem_discharge_base.toml"
for b, reduced in ((0.018, False), (0.025, False), (0.04, True), (0.06, False)):
    # To et al. (2001): 2D discs arch almost surely below about 3 d and rarely above 5 d; each
    # case must either discharge with the discs counted or report the arch (jammed = 1).
    case("dem_discharge", DEMD, f"outlet {b / 0.01:g} d", [f"geometry.outlet_width={b:g}"], "geometry.outlet_width",
         reduced)
case("dem_discharge", "extremes/jam_small_outlet.toml", "outlet 1.8 d, 400 discs (jam_small_outlet.toml)", [],
     "geometry.outlet_width")
case("dem_discharge", DEMD, "outlet 0 (closed: nothing to discharge, outside)", ["geometry.outlet_width=0.0"],
     "geometry.outlet_width")
case("dem_discharge", DEMD, "outlet wider than the silo (outside)", ["geometry.outlet_width=0.11"],
     "geometry.outlet_width")
for depth in (1e-4, 0.01, 1.0):
    case("dem_discharge", DEMD, f"removal depth {depth:g} m", [f"dem.discharge.removal_depth={depth:g}"],
         "dem.discharge.removal_depth", depth == 1e-4)
case("dem_discharge", DEMD, "removal depth 0 (outside)", ["dem.discharge.removal_depth=0.0"],
     "dem.discharge.removal_depth")
case("dem_discharge", DEMD, "friction 0 (pp and pw)", ["dem.contact.pp.mu=0.0", "dem.contact.pw.mu=0.0"], "dem.contact")
case("dem_discharge", DEMD, "friction 10 (pp and pw)", ["dem.contact.pp.mu=10.0", "dem.contact.pw.mu=10.0"],
     "dem.contact")
case("dem_discharge", DEMD, "restitution 0.01", ["dem.contact.pp.restitution=0.01", "dem.contact.pw.restitution=0.01"],
     "restitution")
for kn in (1e4, 1e5, 1e8):
    extra = ["dem.settle.max_time=1.5", "dem.discharge.max_time=0.5"] if kn >= 1e8 else []
    case("dem_discharge", DEMD, f"K_n = {kn:g} N/m/m during discharge", stiffness(kn) + extra, "dem.", kn == 1e5)
case("dem_discharge", DEMD, "stall time 1e-3 s (shorter than a sample)", ["dem.discharge.stall_time=0.001"],
     "dem.discharge.stall_time")

# --- DEM virtual tests (calibration/dem_virtual_lab.hpp, through bench/extremes_lab) ---------
# Table 3 specimen (d = 0.1 m, rho = 1607 kg/m^3), k_n = 1e7 N/m/m; 150 discs, eps_1 to 0.05.
for s, reduced in ((1e3, False), (50e3, True), (5e6, False), (1e8, False)):
    # kappa = k_n / sigma (2D stiffness number): 1e4 at 1 kPa, 2 at 5 MPa, 0.1 at 100 MPa where
    # the overlaps would be sigma d / k_n = 10 d: the engine's overlap stop must end it.
    case("lab", "biaxial", f"biaxial sigma3 = {s:g} Pa", [f"stress={s:g}"], ("overlap_stop", "sigma3"), reduced)
case("lab", "biaxial", "biaxial sigma3 = 0 (outside)", ["stress=0"], "sigma3")
for mu in (0.0, 10.0):
    case("lab", "biaxial", f"biaxial friction {mu:g}", [f"friction={mu:g}"], "friction", mu == 0.0)
    case("lab", "wall_shear", f"wall shear wall friction {mu:g}", [f"wall_friction={mu:g}"], "wall_friction")
# The oedometer seats the specimen at 5 % of sigma_v (50 Pa here, k_n / sigma = 2e5).
case("lab", "oedometer", "oedometer sigma_v = 1e3 Pa", ["stress=1e3"], ("servo_tolerance", "sigma_v_max"))
case("lab", "oedometer", "oedometer sigma_v = 5e6 Pa", ["stress=5e6"], ("overlap_stop", "sigma_v_max"))
case("lab", "oedometer", "oedometer friction 0 (K0 -> 1 for frictionless discs)", ["friction=0"], "friction")
case("lab", "wall_shear", "wall shear sigma_n = 1e3 Pa", ["stress=1e3"], ("servo_tolerance", "sigma_n"))
case("lab", "biaxial", "biaxial 50 discs (the smallest specimen)", ["particles=50"], "specimen_particles")
case("lab", "biaxial", "biaxial 49 discs (outside)", ["particles=49"], "specimen_particles", True)
case("lab", "biaxial", "biaxial 1000 discs", ["particles=1000"], "specimen_particles")
case("lab", "heap", "heap 200 discs (the smallest)", ["particles=200"], "heap_particles")
case("lab", "heap", "heap 100 discs (outside)", ["particles=100"], "heap_particles")
for inertial in (1e-4, 1e-3, 1e-2):
    case("lab", "biaxial", f"biaxial inertial number {inertial:g}", [f"inertial={inertial:g}"], "inertial_number",
         inertial == 1e-2)
case("lab", "biaxial", "biaxial inertial number 0.011 (outside)", ["inertial=0.011"], "inertial_number")
# The scene's bounds of the micro parameters (calibration_schema.cpp) refuse friction above 10.
CALB = "extremes/calibration_base.toml"
case("calibration", CALB, "parameters.friction up to 10.5 (outside)", ["parameters.friction=[0.1,10.5]"],
     "parameters.friction")

# --- FEM discharge -------------------------------------------------------------------------
FEMD = "extremes/fem_discharge_base.toml"
# Jenike's plane-flow mass-flow limit for phi_i = 35 deg, phi_w = 18 deg is 46 deg
# (fem/silo_discharge.hpp, jenike_mass_flow_limit): 5 deg must discharge in mass flow, 60 deg in
# funnel flow. The flow regime needs the outlet resolved: on the 6 x 18 mesh (the outlet
# half-width 1.2 elements) every hopper reads as funnel flow (bench/extremes_report.md), so these
# cases use 12 x 60.
JENIKE_PLANE_LIMIT_DEG = 45.911
for beta in (5.0, 60.0):
    ht = 2.0 / math.tan(math.radians(beta))
    label = f"hopper half-angle {beta:g} deg, discharge (12 x 60 mesh)"
    EXPECT_MASS_FLOW[label] = beta < JENIKE_PLANE_LIMIT_DEG
    case("fem_discharge", FEMD, label,
         ["geometry.bottom=hopper", f"geometry.hopper_height={ht:.6f}", f"geometry.height={ht + 12:.6f}",
          f"solid.fill_height={ht + 11:.6f}", "fem.mesh.nx=12", "fem.mesh.ny=60"], "geometry.hopper_height",
         beta == 60.0)
ht = 2.0 / math.tan(math.radians(5.0))
case("fem_discharge", FEMD, "hopper half-angle 5 deg, discharge, 6 x 60 mesh (outlet 1.2 elements)",
     ["geometry.bottom=hopper", f"geometry.hopper_height={ht:.6f}", f"geometry.height={ht + 12:.6f}",
      f"solid.fill_height={ht + 11:.6f}"], "geometry.hopper_height")
EXPECT_MASS_FLOW["hopper half-angle 5 deg, discharge, 6 x 60 mesh (outlet 1.2 elements)"] = True
case("fem_discharge", FEMD, "coarse vertical mesh 6 x 18 (elements about 2.5 x the half outlet high)",
     ["fem.mesh.ny=18"], "fem.mesh.ny")
for phi in (5.0, 60.0):
    case("fem_discharge", FEMD, f"phi = {phi:g} deg, discharge",
         [f"solid.phi_i={phi}", f"solid.phi_w={min(18.0, phi - 1):g}", f"solid.phi_r={min(35.0, phi):g}"],
         "solid.phi_i", phi == 5.0)
case("fem_discharge", FEMD, "nu = 0.499, discharge", ["fem.material.poisson=0.499"], "fem.material.poisson", True)
for e in (1e3, 1e4):
    case("fem_discharge", FEMD, f"weak solid: linear E = {e:g} Pa, discharge",
         ["fem.material.elasticity=linear", f"fem.material.young={e:g}"], "fem.material.young")
for u in (1e-6, 0.01, 1.0, 10.0):
    case("fem_discharge", FEMD, f"gate displacement {u:g} m", [f"fem.discharge.outlet_displacement={u:g}"],
         "fem.discharge.outlet_displacement", u == 1e-6)
# The same runs that stop on a gate increment too large, with 4 times as many.
for label, over in (("gate displacement 10 m", ["fem.discharge.outlet_displacement=10"]),
                    ("phi = 60 deg, discharge", ["solid.phi_i=60.0", "solid.phi_w=18", "solid.phi_r=35"])):
    case("fem_discharge", FEMD, label + ", 40 gate steps", over + ["fem.discharge.steps=40"], "fem.discharge.steps")
ht = 2.0 / math.tan(math.radians(5.0))
label = "hopper half-angle 5 deg, discharge (12 x 60 mesh), 40 gate steps"
EXPECT_MASS_FLOW[label] = True
case("fem_discharge", FEMD, label,
     ["geometry.bottom=hopper", f"geometry.hopper_height={ht:.6f}", f"geometry.height={ht + 12:.6f}",
      f"solid.fill_height={ht + 11:.6f}", "fem.mesh.nx=12", "fem.mesh.ny=60", "fem.discharge.steps=40"],
     "fem.discharge.steps")
case("fem_discharge", FEMD, "gate displacement 0 (outside)", ["fem.discharge.outlet_displacement=0.0"],
     "fem.discharge.outlet_displacement")
case("fem_discharge", FEMD, "1 gate step", ["fem.discharge.steps=1"], "fem.discharge.steps")

# --- Calibration targets -------------------------------------------------------------------
case("calibration", CALB, "phi_i = 60 deg, discs without rolling resistance",
     ["parameters.rolling_resistance=[0.0,0.0]", "targets.phi_i=60.0"], "targets.phi_i", True)
case("calibration", CALB, "phi_i = 35 deg, discs without rolling resistance (issue 5)",
     ["parameters.rolling_resistance=[0.0,0.0]"], "targets.phi_i")
case("calibration", CALB, "phi_w = 40 deg above phi_i = 35 deg", ["targets.phi_w=40.0"], "targets.phi_w")
case("calibration", CALB, "phi_i = 1 deg (below frictionless discs)", ["targets.phi_i=1.0"], "targets.phi_i")
case("calibration", CALB, "K0 = -0.5 (outside)", ["targets.k0=-0.5"], "targets.k0")
case("calibration", CALB, "K0 = 2 (above 1: no normally consolidated packing)", ["targets.k0=2.0"], "targets.k0")
case("calibration", CALB, "reachable control: phi_i = 30, phi_w = 18 deg", ["targets.phi_i=30.0"], "targets")

# A refusal must name the parameter (the case's key) and its limit: an allowed range, a bound or
# the limit it crossed.
LIMIT_WORDS = ("allowed", "limit", "at most", "at least", "<", ">", "range", "need", " than ", "threshold")


def names_limit(msg):
    return any(w in msg for w in LIMIT_WORDS)


def checks(kind, scalars, log, label="", overrides=(), result=None):
    """Return (ok, detail) from the run's own scalar results (and its log)."""
    # nlohmann-json writes NaN and infinities as null.
    # transition_height_* is NaN by definition when no flowing row reaches both walls (funnel
    # flow or no flow: dem/flow_diagnostics.hpp); any other non-finite value is a failure.
    # So is the FEM's effective_transition_height when the flow does not reach the wall
    # (fem/silo_discharge.hpp).
    bad = [k for k, v in scalars.items() if (v is None or not math.isfinite(v))
           and not k.startswith("transition_height_") and k != "effective_transition_height"]
    if bad:
        return False, "non-finite: " + ", ".join(bad[:4])
    detail = []
    ok = True
    eq = scalars.get("equilibrium_error")
    if eq is not None:
        limit = {"analytic": 1e-3, "fem": 1e-6, "fem_discharge": 1e-6}.get(kind, 0.01)
        detail.append(f"equilibrium {eq:.1e} (< {limit:g})")
        ok &= eq < limit
    ov = scalars.get("largest_overlap_fraction")
    if ov is not None:
        # The engine stops a run past dem.safety.overlap_stop (0.5 d); a finished run reports
        # its largest overlap, which impacts may push past the 0.1 d warning.
        detail.append(f"overlap {ov:.3f} d")
        ok &= ov < 0.5
    settled = scalars.get("settled")
    if settled is not None:
        detail.append("settled" if settled == 1 else "not settled by dem.settle.max_time")
        ok &= settled == 1
    conv = scalars.get("converged")
    if conv is not None:
        detail.append("converged" if conv == 1 else "not converged")
        ok &= conv == 1
    for k in ("janssen_p_bottom", "weight"):
        if k in scalars and scalars[k] < 0:
            ok = False
            detail.append(f"{k} < 0")
    if kind == "dem_discharge":
        ok2, d2 = discharge_checks(scalars, log, result)
        ok &= ok2
        detail.append(d2)
    if kind == "fem_discharge":
        ok2, d2 = fem_discharge_checks(scalars, log, EXPECT_MASS_FLOW.get(label), overrides)
        ok &= ok2
        detail.append(d2)
    if kind == "calibration":
        ok2, d2 = calibration_checks(scalars, log)
        ok &= ok2
        detail.append(d2)
    return ok, "; ".join(detail) if detail else "finished"


def discs_below_outlet(result):
    """Discs of the final state wholly below the outlet plane y = 0 (None: not readable)."""
    try:
        import h5py
        with h5py.File(result, "r") as f:
            y, d = f["fields/particles/y"][:], f["fields/particles/d"][:]
        return int(sum(1 for yi, di in zip(y, d) if yi + 0.5 * di < 0.0))
    except Exception:  # noqa: BLE001 - any failure to read is reported as unreadable
        return None


def discharge_checks(s, log, result):
    """Mass conservation (every disc is in the silo or was counted out, with its mass) and a
    clean outcome: flowed (discs left), jammed (an arch reported, in the log too) or drained."""
    ok, d = True, []
    n0, nr, nl = (s.get(k) for k in ("discharge_initial_particles", "discharge_removed_particles",
                                      "discharge_remaining_particles"))
    if None in (n0, nr, nl):
        return False, "discharge scalars missing"
    bal = n0 - nr - nl
    d.append(f"discs {n0:.0f} = {nr:.0f} out + {nl:.0f} in" + ("" if bal == 0 else f" (balance {bal:+.0f})"))
    ok &= bal == 0
    # Each removed disc has a diameter within the truncated distribution (dem_base: d = 0.01 m,
    # CoV 5 %, truncated at 2 sd, rho = 1190 kg/m^3): the removed mass per disc lies between the
    # masses of the smallest and the largest disc.
    if nr > 0:
        per = s.get("discharge_removed_mass", 0.0) / nr
        lo, hi = (1190.0 * math.pi * (0.01 * f) ** 2 / 4.0 for f in (0.9, 1.1))
        d.append(f"mass per removed disc {per:.3g} kg/m (in [{lo:.3g}, {hi:.3g}])")
        ok &= lo <= per <= hi
    jammed = s.get("jammed", 0.0) == 1
    if jammed:
        arch = s.get("arch_particles", 0.0)
        d.append(f"JAMMED after {nr:.0f} discs, arch holds {arch:.0f}")
        ok &= arch > 0 and "JAMMED" in log
        # An arch holds every disc left: none may be in flight below the outlet (y + r < 0, below
        # every wall) in the final state.
        falling = discs_below_outlet(result)
        if falling is None:
            d.append("final state unreadable")
            ok = False
        elif falling:
            d.append(f"but {falling} discs are falling below the outlet")
            ok = False
    elif s.get("drained", 0.0) == 1:
        d.append("drained")
        ok &= nl == 0 or nr > 0
    else:
        q = s.get("flow_rate_mass", 0.0)
        d.append(f"flowing, W = {q:.3g} kg/s/m")
        ok &= nr > 0 and q > 0
    return ok, ", ".join(d)


def override(overrides, key, default):
    for o in overrides:
        if o.startswith(key + "="):
            return float(o.split("=", 1)[1])
    return default


def fem_discharge_checks(s, log, mass_flow_expected=None, overrides=()):
    ok, d = True, []
    # Along the whole gate path the gate may pull on the solid at most by the tensile strength of
    # the Mohr-Coulomb solid, the apex c cot(phi) (fem_discharge_base: c = 1 kPa), over the half
    # gate B/2 of the half model: a larger pull is a solid held up by a tension it cannot carry.
    phi = math.radians(override(overrides, "solid.phi_i", 35.0))
    b = override(overrides, "geometry.outlet_width", 1.0)
    pull = 1000.0 / math.tan(phi) * 0.5 * b
    path = [float(r) for r in re.findall(r"gate lowered [0-9.eE+-]+ m: reaction ([0-9.eE+-]+) N/m", log)]
    if path:
        lo = min(path)
        d.append(f"least gate reaction on the path {lo:.4g} N/m (>= -c cot phi B/2 = {-pull:.4g})")
        ok &= lo >= -pull
    mf = s.get("mass_flow", 0.0) == 1
    eth = s.get("effective_transition_height")
    d.append(("mass flow" if mf else "funnel flow") + (f", effective transition {eth:.3g} m" if eth is not None
                                                      and math.isfinite(eth) else ", flow does not reach the wall"))
    if mass_flow_expected is not None:
        d.append(f"Jenike: {'mass' if mass_flow_expected else 'funnel'} flow expected")
        ok &= mf == mass_flow_expected
    conv = s.get("discharge_converged")
    eq = s.get("discharge_equilibrium_error")
    if conv is None or eq is None:
        return False, "discharge scalars missing"
    d.append("discharge converged" if conv == 1 else "discharge NOT converged")
    d.append(f"discharge equilibrium {eq:.1e} (< 1e-06)")
    ok &= conv == 1 and eq < 1e-6
    r0, r1 = s.get("gate_reaction_filled", 0.0), s.get("gate_reaction_residual", 0.0)
    d.append(f"gate {r0:.4g} -> {r1:.4g} N/m")
    # Lowering the gate relieves it (an active trapdoor, Terzaghi 1936): the reaction drops.
    ok &= r1 <= r0 * (1 + 1e-9)
    fi = s.get("flow_initiated", 0.0) == 1
    d.append("flow initiated" if fi else "flow not initiated (reported)")
    if not fi:
        ok &= "not" in log.lower() and "initiat" in log.lower()
    return ok, ", ".join(d)


def calibration_checks(s, log):
    """An inverse calibration either reaches its targets or says they are out of reach, with
    the closest point it found."""
    reached = s.get("calibration_reached")
    if reached is None:
        return False, "calibration_reached missing"
    if reached == 1:
        return True, "targets reached"
    ok = "not reached" in log and "closest point" in log
    verdict = next((l.strip() for l in log.splitlines() if "outside what" in l or "not reachable" in l
                    or "budget ran out" in l), "")
    closest = next((l.strip() for l in log.splitlines() if "closest point" in l), "")
    return ok, "UNREACHED: " + closest + (" / " + verdict if verdict else "")


# Quasi-static limit of the virtual tests (GDR MiDi 2004, Eur. Phys. J. E 14:341): I < 1e-3.
QUASI_STATIC_I = 1e-3


def lab_checks(test, j, args):
    if not j.get("finite", False):
        return False, "non-finite curve"
    d, ok = [], True
    inertial = j.get("inertial_number", 0.0)
    if test == "biaxial":
        phi = j["phi_peak_deg"]
        d.append(f"phi_peak {phi:.1f} deg, eps_1 to {j['axial_strain_end']:.3f}")
        # Frictionless discs still interlock (a few degrees); no friction angle reaches 90 deg.
        ok &= 0.0 < phi < 90.0 and j["points"] > 10
    elif test == "oedometer":
        k0 = j["k0_at_max"]
        d.append(f"K0 {k0:.3f} at sigma_v {j['sigma_v_max']:.3g} Pa")
        ok &= 0.0 < k0 <= 1.05  # a granular K0 > 1 needs locked-in stress; 5 % servo/sampling noise
    elif test == "wall_shear":
        m, mu_w = j["mobilised_wall_friction_max"], j["wall_friction"]
        d.append(f"tau/sigma_n max {m:.3f} (Coulomb bound mu_w = {mu_w:g})")
        # Coulomb at each wall contact, |f_t| <= mu_w f_n, summed over the flat strip.
        ok &= m <= mu_w * (1 + 1e-9) and j["points"] > 10
    elif test == "heap":
        phi_r = j["repose_deg"]
        # Discs without rolling resistance pile at 15-22 deg (docs/models.md [M]); the lab's
        # own validation test widens the band by 3 deg for 300 discs (12-25 deg).
        d.append(f"phi_r {phi_r:.1f} deg (smooth discs: 12-25 deg)")
        ok &= 12.0 < phi_r < 25.0
    if inertial > 0:
        qs = inertial < QUASI_STATIC_I * (1 + 1e-9)
        d.append(f"I = {inertial:.2g}" + ("" if qs else " > 1e-3: NOT quasi-static (reported)"))
    d.append(f"{j['steps']} steps")
    return ok, "; ".join(d)


def names_key(msg, key):
    """The case's key, or one of its alternatives (a tuple), appears in the message."""
    return any(k in msg for k in (key if isinstance(key, tuple) else (key,)))


def run_with_timeout(cmd, timeout):
    """The finished process and its wall time, or None and the time waited if it gave no answer
    within `timeout` s (a hang)."""
    t0 = time.time()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, time.time() - t0
    return p, time.time() - t0


def run_lab(lab, test, label, overrides, key, timeout):
    cmd = [lab, f"test={test}"] + overrides
    p, dt = run_with_timeout(cmd, timeout)
    if p is None:
        return "failed", f"no answer within {timeout} s (hang)", dt
    msg = (p.stderr.strip().splitlines() or [""])[-1].replace("|", "/")
    if p.returncode in (1, 2):
        if names_key(msg, key) and names_limit(msg):
            return "refused", ("at run time: " if p.returncode == 1 else "") + msg, dt
        return "failed", f"exit {p.returncode} without naming {key} and its limit: {msg}", dt
    if p.returncode != 0:
        return "failed", f"exit {p.returncode}: {msg}", dt
    if label.endswith("(outside)"):
        return "failed", "a value outside the allowed range ran instead of being refused", dt
    ok, detail = lab_checks(test, json.loads(p.stdout.strip().splitlines()[-1]), overrides)
    return ("sound" if ok else "failed"), detail, dt


def run_case(silo, engine, base, label, overrides, key, tmp, timeout):
    # A fresh folder per case: a calibration's cache and material files go beside its result.
    work = tempfile.mkdtemp(dir=tmp)
    out = os.path.join(work, "case.h5")
    # One thread: the suite's scenes are tiny, and on tiny scenes a second thread costs more in
    # synchronisation than it saves.
    cmd = [silo, "run", scene(base), "-o", out, "--no-plot", "--threads", "1"]
    for o in overrides:
        cmd += ["--set", o]
    p, dt = run_with_timeout(cmd, timeout)
    if p is None:
        return "failed", f"no answer within {timeout} s (hang)", dt
    log = p.stdout + p.stderr
    msg = (p.stderr.strip().splitlines() or [""])[-1]
    msg = msg.replace(ROOT + os.sep, "").replace(work + os.sep, "")  # the table names no machine paths
    msg = msg.replace("|", "/")
    if p.returncode == 2:
        if key in msg and names_limit(msg):
            return "refused", msg, dt
        return "failed", "refused without naming " + key + " and its limit: " + msg, dt
    if p.returncode == 1 and "fem.discharge.steps" in msg and override(overrides, "fem.discharge.steps", 10) > 10:
        # The case already follows the message's advice (more, smaller gate increments than the
        # base scene's 10).
        return "failed", "still no convergence with more gate steps, as the message advises: " + msg, dt
    # A stop that names one of the case's own keys (a case changes one or two) and its limit is
    # a refusal too: e.g. the FEM discharge's held gate pulling beyond the tensile strength of a
    # phi = 60 deg solid names solid.phi_i, whatever the case's headline key.
    own = any(o.split("=", 1)[0] in msg for o in overrides)
    if p.returncode == 1 and ("dem.safety" in msg or "dem.settle" in msg or "fem.discharge.steps" in msg
                              or key in msg or own) and names_limit(msg):
        # A run-time limit (overlap, blow-up) that names its parameter and limit is a refusal.
        return "refused", "at run time: " + msg, dt
    if p.returncode != 0:
        return "failed", f"exit {p.returncode}: " + msg, dt
    if label.endswith("(outside)"):
        return "failed", "a value outside the allowed range ran instead of being refused", dt
    show = subprocess.run([silo, "show", "--json", out], capture_output=True, text=True)
    if show.returncode != 0:
        return "failed", "result unreadable: " + show.stderr.strip(), dt
    ok, detail = checks(engine, json.loads(show.stdout)["scalars"], log, label, overrides, out)
    return ("sound" if ok else "failed"), detail.replace("|", "/"), dt


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--silo", default=os.path.join(ROOT, "build", "bin", "silo"))
    ap.add_argument("--lab", default=None, help="extremes_lab executable (default: beside silo, ../bench/)")
    ap.add_argument("--no-lab", action="store_true", help="skip the virtual tests (a build without bench/)")
    ap.add_argument("--reduced", action="store_true")
    ap.add_argument("--only", default=None, help="run only the engines of this comma-separated list")
    ap.add_argument("--out", default=None, help="Markdown table (default: print only)")
    ap.add_argument("--timeout", type=float, default=600.0)
    a = ap.parse_args()
    lab = a.lab or os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(a.silo))), "bench", "extremes_lab")
    only = set(a.only.split(",")) if a.only else None
    rows, totals = [], {"sound": 0, "refused": 0, "failed": 0}
    per_engine = {}
    with tempfile.TemporaryDirectory() as tmp:
        for engine, base, label, overrides, key, reduced in CASES:
            if a.reduced and not reduced:
                continue
            if (only and engine not in only) or (a.no_lab and engine == "lab"):
                continue
            if engine == "lab":
                cls, detail, dt = run_lab(lab, base, label, overrides, key, a.timeout)
            else:
                cls, detail, dt = run_case(a.silo, engine, base, label, overrides, key, tmp, a.timeout)
            totals[cls] += 1
            per_engine.setdefault(engine, {"sound": 0, "refused": 0, "failed": 0})[cls] += 1
            rows.append(f"| {engine} | {label} | `{' '.join(overrides)}` | **{cls}** | {detail} | {dt:.1f} |")
            print(f"{cls:8s} {engine:9s} {label}: {detail} [{dt:.1f} s]", flush=True)
    table = ["| engine | case | overrides | class | detail | s |", "|---|---|---|---|---|---|"] + rows
    summary = f"Totals: {totals['sound']} sound, {totals['refused']} refused, {totals['failed']} failed."
    by = ["| engine | sound | refused | failed |", "|---|---|---|---|"] + [
        f"| {e} | {t['sound']} | {t['refused']} | {t['failed']} |" for e, t in per_engine.items()]
    print(summary)
    if a.out:
        with open(a.out + ".partial", "w") as f:
            f.write("# Extremes suite\n\nRegenerate: `/usr/bin/python3 bench/extremes.py --silo build/bin/silo "
                    "--out bench/extremes_report.md` (the virtual tests run `build/bench/extremes_lab`)\n\n"
                    + summary + "\n\n" + "\n".join(by) + "\n\n" + NOTES + "\n" + "\n".join(table) + "\n")
        os.replace(a.out + ".partial", a.out)
    return 1 if totals["failed"] else 0


NOTES = """Engines: `analytic`, `dem` (filling), `dem_discharge`, `lab` (the DEM virtual tests of
calibration/dem_virtual_lab.hpp, one test per case through `bench/extremes_lab`: the lab has no
scene keys and `silo calibrate` runs a fixed plan of 8 tests, about 40 s; 150-disc specimens,
eps_1 to 0.05, k_n = 1e7 N/m/m, Table 3 discs), `fem` (filling), `fem_discharge`, `calibration`
(inverse calibration on the disc surrogate: targets outside the reachable set).

Checks of a sound run (`silo show --json` scalars, and the log): equilibrium, overlap, settled,
converged; a DEM discharge also needs the disc count balance, a mass per removed disc within the
truncated size distribution and a clean outcome (flowing, drained, or JAMMED with its arch in the
result and the log); a FEM discharge needs discharge convergence and equilibrium, a gate reaction
that drops, never a gate pulling on the solid by more than its tensile strength c cot(phi) over
B/2 anywhere on the gate path, and for a hopper Jenike's regime (mass flow below the plane-flow
limit of 46 deg, funnel flow above); a calibration is reached or says 'not reached' with the
closest point; a virtual test needs a finite curve, a peak friction angle in (0, 90) deg, K0 in
(0, 1.05], the wall shear within the Coulomb bound mu_w, a heap of smooth discs within 12-25 deg,
and an inertial number above 1e-3 is reported as not quasi-static. A refused run must name the
parameter and its limit (a bound, an allowed range, or the limit it crossed).

Bugs the suite found, fixed on this branch (each with a test):
- DEM discharge: a removal line deeper than a disc falls in `dem.discharge.stall_time` (removal
  depth 1 m, stall 0.3 s) reported JAMMED with 38 discs in free fall below the outlet; the stall
  clock now runs only while no disc is in flight below the outlet, and a stall time shorter than
  one sample plus the fall off the outlet, sqrt(2 d_max / g), is refused (1e-3 s read as a jam at
  the first sample). tests/dem/discharge_test.cpp.
- DEM virtual lab, biaxial: the proportional confining servo lags the dilating specimen (mean
  sigma_xx 1.33 sigma3 at 50 kPa, 3.8 sigma3 at 1 kPa), and the deviator was sigma_yy - sigma_xx
  read at the target sigma3: phi_peak 28.7 deg instead of the specimen's 23.1 deg at 50 kPa, 54
  deg at 1 kPa and 68 deg at 100 Pa for discs of mu = 0.5. The deviator is now the measured stress
  ratio at the target sigma3, and a test whose servo held sigma_xx outside 0.5-2 sigma3 stops,
  naming inertial_number. The servo itself still lags (see open items).
- DEM virtual lab, heap: 50 discs gave phi_r 7.5-7.8 deg for discs that pile at 17-19 deg (100: 14-15,
  and 11.2 in a later run; 200: 16-19); heaps under 200 discs are refused.
- Calibration: targets phi_w = 40 deg with phi_i = 35 deg were "reached" (surrogate); a wall rougher
  than the solid shears inside the solid, so the pair is refused (phi_w <= phi_i).
- FEM discharge: a gate increment too large (1 gate step, or 10 m in 10 steps) stopped with "did
  not converge" naming no parameter; the message now names fem.discharge.steps. With 40 steps the
  10 m run is sound.
- FEM discharge, the held gate pulled on the solid along its path by more than the solid's tensile
  strength c cot(phi) over B/2: on a mesh coarse in the vertical (fem.mesh.ny=18: -1.03e4 N/m,
  fourteen times -714 N/m; every hopper funnel flow there) and with phi_i = 60 deg (6 x 60, 40
  steps: -1490 N/m against -289 N/m). The discharge now refuses an element row over the gate
  taller than the outlet width B (the arch over the outlet, span B and rise B/2, must not fall
  inside one linear element row), naming fem.mesh.ny and its minimum; with
  fem.discharge.stop_on_gate_tension = true (set in fem_discharge_base.toml; the default warns and
  writes gate_tension_exceeded = 1, since the tests' 10 x 30 sand mesh pulls 3.2 kN/m at 4 mm too)
  it stops at the first gate step pulling beyond c cot(phi) B/2, naming solid.phi_i and the limit
  (a held gate cannot let the
  solid tear off it; releasing the pulling gate nodes one at a time, an active set, was tried:
  the released solid then has no static solution and 6 sound cases stopped converging). A run-time
  stop naming one of the case's own override keys and its limit counts as refused.
- FEM discharge: the watchdog Newton (fem.solver.watchdog, merged after the last report) stopped the
  base scene with a 0.01 m or 1 m gate, nu = 0.499 and a 10 m gate in 40 steps after 6 cut-backs;
  an increment that does not converge is now retried with backtracking at every iteration before
  it is cut back, and those runs are sound again. The 5 deg hopper on 6 x 60 in 10 steps, sound
  before the watchdog, then stopped at 0.0126 m (refused: names fem.discharge.steps); sound again
  with the fallback below.
- FEM discharge: the 5 deg hopper on 12 x 60 in 40 gate steps stopped at 0.0079 m after 6
  cut-backs (failed): the residual, about 6 N/m against 3e-4, sat at the hopper-wall contact
  nodes between stick and slip, and neither Newton variant, nor halving the increment, nor (tried)
  the initial-stiffness iteration under Anderson mixing passed it. An increment that neither the
  watchdog Newton nor Newton with backtracking converges is now retried with pseudo-transient
  continuation (fem/nonlinear_solver.hpp: the backward-Euler steps of an overdamped motion, its
  pseudo time step grown as the residual falls, Kelley & Keyes 1998) before it is cut back, and
  the log names the fallback that converged it. That case is sound (mass flow, as Jenike
  predicts), and so are three that were refused (stopped, advising more gate steps): 1 gate step,
  the 10 m gate in 10 steps, and the 5 deg hopper on 6 x 60 in 10 steps.
  tests/fem/silo_discharge_test.cpp (one gate step), tests/fem/nonlinear_solver_test.cpp.

Open, reported to the lead (files under change by others; the scene is the case's overrides on
its base scene in data/extremes/):
- The confining servo of the DEM lab lags by a fraction growing as inertial_number / sqrt(sigma3)
  (5 x lateral wall travel per update / wall-contact overlap): the biaxial at 50 kPa runs at a mean
  sigma_xx of 1.33 sigma3; the apparent cohesion of 15-20 kPa noted in
  tests/calibration/dem_virtual_lab_test.cpp is likely this lag. Needs integral or feed-forward
  action (calibration/dem_virtual_lab.cpp). bench/calibration_dem_results.md predates the fix.
- DEM lab consolidation at a tiny stress (oedometer to 1 kPa: seated at 50 Pa, k_n / sigma = 2e5)
  used to run 4e6 steps (about 90 s) before it stopped; it is now refused before the first step
  (k_n / sigma above 2e4 for the oedometer, biaxial and wall shear), naming the stress key and the
  smallest allowed stress at the given stiffness.
"""


if __name__ == "__main__":
    sys.exit(main())
