#include "design_loads.hpp"

#include <algorithm>

#include "silo/core/en1991_4.hpp"
#include "silo/core/enum_names.hpp"
#include "silo/core/error.hpp"
#include "silo/core/result_store.hpp"
#include "silo/core/units.hpp"
#include "silo/fem/silo_discharge.hpp"

namespace fs = std::filesystem;

namespace silo::cli {

namespace {

PressureProfile read_profile(const ResultReader& r, const std::string& group) {
  PressureProfile p;
  if (!r.exists(group + "/z")) return p;
  p.z = r.read_vector(group + "/z");
  p.p = r.read_vector(group + "/normal");
  return p;
}

// EN 1991-4 on the vertical wall as a designer takes it: at each height the largest of its
// three load cases (Table 3.1).
PressureProfile en_vertical_wall(const ResultReader& r, const std::string& state) {
  PressureProfile env;
  for (const EnLoadCase c :
       {EnLoadCase::kMaxNormalPressure, EnLoadCase::kMaxWallFriction, EnLoadCase::kMaxVerticalLoad}) {
    // The names the analytic stage writes its load cases under (workflows/src/run_analytic.cpp).
    const PressureProfile p = read_profile(r, "/profiles/" + state + "/en1991_4_" + load_case_name(c));
    if (p.empty()) continue;
    if (env.empty()) {
      env = p;
      continue;
    }
    if (p.z.size() != env.z.size())
      throw RunError("design: EN load cases on different heights in " + r.path().string());
    for (std::size_t i = 0; i < p.p.size(); ++i) env.p[i] = std::max(env.p[i], p.p[i]);
  }
  return env;
}

// The mean of a profile over heights [a, b] (trapezoidal rule on its points, linear between
// them); NaN if the profile does not reach into [a, b].
double mean_over(const PressureProfile& p, double a, double b) {
  double area = 0.0, length = 0.0;
  for (std::size_t i = 1; i < p.z.size(); ++i) {
    double lo = p.z[i - 1], hi = p.z[i], plo = p.p[i - 1], phi = p.p[i];
    if (lo > hi) {
      std::swap(lo, hi);
      std::swap(plo, phi);
    }
    const double x0 = std::max(lo, a), x1 = std::min(hi, b);
    if (!(x1 > x0)) continue;
    const auto at = [&](double x) { return plo + (phi - plo) * (x - lo) / (hi - lo); };
    area += 0.5 * (at(x0) + at(x1)) * (x1 - x0);
    length += x1 - x0;
  }
  return length > 0.0 ? area / length : NAN;
}

// EN's pressure averaged over the FEM's windows, each over the wall part it lies on: the two
// compared like with like, band against band. A vertical-wall window is covered by the solid
// from its foot up (wall_windows.hpp), so the top one, which reaches past the FEM's surface,
// is averaged over its covered part, as the FEM's mean is.
WindowProfile en_over_windows(const PressureProfile& wall, const PressureProfile& hopper, const WindowProfile& fem) {
  WindowProfile w = fem;
  for (std::size_t i = 0; i < w.p.size(); ++i)
    w.p[i] = w.hopper[i] ? mean_over(hopper, w.z0[i], w.z1[i])
                         : mean_over(wall, w.z0[i], std::min(w.z1[i], w.z0[i] + w.covered[i]));
  return w;
}

// The normal force of a profile on the vertical wall (z >= h_t), trapezoidal rule.
double vertical_wall_force(const PressureProfile& p, double transition) {
  double f = 0.0;
  for (std::size_t i = 1; i < p.z.size(); ++i) {
    const double a = std::max(p.z[i - 1], transition), b = std::max(p.z[i], transition);
    if (a == b) continue;
    f += 0.5 * (p.p[i - 1] + p.p[i]) * std::abs(a - b);
  }
  return f;
}

double scalar_or_nan(const ResultReader& r, const std::string& name) {
  const auto& s = r.scalars();
  const auto it = s.find(name);
  return it == s.end() ? NAN : it->second.value;
}

WindowProfile read_windows(const ResultReader& r, const std::string& group) {
  WindowProfile w;
  if (!r.exists(group + "/normal")) return w;
  w.z0 = r.read_vector(group + "/z0");
  w.z1 = r.read_vector(group + "/z1");
  w.p = r.read_vector(group + "/normal");
  for (double h : r.read_vector(group + "/hopper")) w.hopper.push_back(h != 0.0);
  w.covered = r.read_vector(group + "/covered");
  return w;
}

// The worse of two walls' zone maxima (NaN where a wall has no value: the half model's left).
ZoneValues worse(const ZoneValues& a, const ZoneValues& b) {
  ZoneValues out = a;
  for (std::size_t i = 0; i < out.size(); ++i)
    if (std::isnan(out[i]) || b[i] > out[i]) out[i] = b[i];
  return out;
}

double larger(double a, double b) { return std::isnan(a) || b > a ? b : a; }

void read_state(const ResultReader& fem, const ResultReader& an, const std::string& state, const DesignCase& c,
                double band, StateLoads& out) {
  const std::string g = "/profiles/" + state;
  out.fem = read_profile(fem, g + "/fem_right");
  out.fem_left = read_profile(fem, g + "/fem_left");  // a full model's (an eccentric case's) left wall
  const PressureProfile wall = en_vertical_wall(an, state), hopper = read_profile(an, g + "/en1991_4_hopper");
  out.en = wall;  // EN's envelope: the vertical wall's, then the hopper's from the transition down
  out.en.z.insert(out.en.z.end(), hopper.z.begin(), hopper.z.end());
  out.en.p.insert(out.en.p.end(), hopper.p.begin(), hopper.p.end());
  out.slice = read_profile(an, g + "/slice");
  if (out.fem.empty() || out.en.empty())
    throw RunError("no " + state + " FEM or EN profile in " + fem.path().string() + " / " + an.path().string());
  out.fem_windows = read_windows(fem, g + "/fem_right_windows");
  out.fem_left_windows = read_windows(fem, g + "/fem_left_windows");
  const WindowProfile& left_windows = out.fem_left_windows;
  // The worse wall in each zone: the two walls differ when the outlet is off-centre.
  out.fem_peak = worse(zone_maxima(out.fem, c, band), zone_maxima(out.fem_left, c, band));
  out.en_peak = zone_maxima(out.en, c, band);
  if (out.fem_windows.empty()) {
    out.fem_max = out.fem_peak;
    out.en_max = out.en_peak;
  } else {
    out.en_windows = en_over_windows(wall, hopper, out.fem_windows);
    out.fem_max = zone_maxima(out.fem_windows, c, band);
    out.en_max = zone_maxima(out.en_windows, c, band);
    if (!left_windows.empty()) {
      out.fem_max = worse(out.fem_max, zone_maxima(left_windows, c, band));
      out.en_max = worse(out.en_max, zone_maxima(en_over_windows(wall, hopper, left_windows), c, band));
    }
  }
  if (c.hopper() && hopper.empty()) {
    // An asymmetric hopper has no EN hopper load (run_analytic.cpp): EN's values in the
    // transition band would be its vertical wall's alone, against the FEM's hopper corner, so
    // the transition and the hopper have no EN maximum rather than a partial one.
    for (Zone z : {Zone::kTransition, Zone::kHopper})
      out.en_max[static_cast<std::size_t>(z)] = out.en_peak[static_cast<std::size_t>(z)] = NAN;
  }
  out.slice_max = zone_maxima(out.slice, c, band);
  const std::string st = state == "filled" ? "filled" : "discharge";
  out.fem_wall_force = larger(scalar_or_nan(fem, "wall_resultant_vertical_normal_" + st),
                              scalar_or_nan(fem, "wall_resultant_left_vertical_normal_" + st));
  out.en_wall_force = vertical_wall_force(out.en, c.hopper_height);
}

}  // namespace

const char* zone_name(Zone z) {
  // string_view literals: data() is the NUL-terminated literal.
  static constexpr std::array<std::string_view, 3> kNames{"wall", "transition", "hopper"};
  return enum_name(kNames, z).data();
}

namespace {

Zone zone_of(double z, const DesignCase& c, double band) {
  const double half = band * c.width, t = c.hopper_height;
  return !c.hopper() || z > t + half ? Zone::kWall : (z >= t - half ? Zone::kTransition : Zone::kHopper);
}

void raise(ZoneValues& out, Zone zone, double p) {
  double& m = out[static_cast<std::size_t>(zone)];
  if (std::isnan(m) || p > m) m = p;
}

}  // namespace

ZoneValues zone_maxima(const PressureProfile& p, const DesignCase& c, double band) {
  ZoneValues out = no_zone_values();
  for (std::size_t i = 0; i < p.z.size(); ++i) raise(out, zone_of(p.z[i], c, band), p.p[i]);
  return out;
}

ZoneValues zone_maxima(const WindowProfile& w, const DesignCase& c, double band) {
  ZoneValues out = no_zone_values();
  for (std::size_t i = 0; i < w.p.size(); ++i) raise(out, zone_of(0.5 * (w.z0[i] + w.z1[i]), c, band), w.p[i]);
  return out;
}

CaseLoads read_case_loads(const fs::path& fem_result, const fs::path& analytic_result, const DesignCase& c, double band,
                          bool discharge) {
  CaseLoads out;
  try {
    const ResultReader fem(fem_result), an(analytic_result);
    read_state(fem, an, "filled", c, band, out.filled);
    if (discharge) read_state(fem, an, "discharge", c, band, out.discharge);
    out.unit_weight = scalar_or_nan(fem, "unit_weight");
    out.converged =
        scalar_or_nan(fem, "converged") == 1.0 && (!discharge || scalar_or_nan(fem, "discharge_converged") == 1.0);
    out.fem_mass_flow = discharge ? scalar_or_nan(fem, "mass_flow") : NAN;
    out.fem_k = scalar_or_nan(fem, "k_global");
    out.en_large_eccentricity = scalar_or_nan(an, "en_large_eccentricity") == 1.0;
    out.en_hopper_missing = c.hopper() && !an.exists("/profiles/filled/en1991_4_hopper/z");
    out.en_patch_c_pf = scalar_or_nan(an, "en_patch_c_pf");
    out.en_patch_c_pe = scalar_or_nan(an, "en_patch_c_pe");
    out.en_slenderness = an.has_attribute("/profiles/filled", "en_slenderness")
                             ? an.string_attribute("/profiles/filled", "en_slenderness")
                             : "";
    out.ok = true;
  } catch (const std::exception& e) {
    out.note = e.what();
  }
  return out;
}

double jenike_limit_deg(double phi_i_deg, double phi_w_deg, bool conical) {
  return fem::jenike_mass_flow_limit(phi_i_deg * kDeg, phi_w_deg * kDeg, !conical) / kDeg;
}

std::string predicted_flow_pattern(const DesignCase& c, double phi_i_deg, double phi_w_deg) {
  if (!c.hopper()) return "funnel";
  const double widest =
      c.eccentric() ? std::atan((0.5 * c.width + c.outlet_offset() - 0.5 * c.outlet_width) / c.hopper_height) / kDeg
                    : c.half_angle;
  return widest <= jenike_limit_deg(phi_i_deg, phi_w_deg, c.axisymmetric) ? "mass" : "funnel";
}

}  // namespace silo::cli
