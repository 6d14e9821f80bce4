// EN 1991-4:2006 filling and discharge pressures on vertical walls.
//
// Sources and how sure each formula is:
// - Janssen form, Table 3.1 combinations, patch loads, slender discharge factors: encalmo
//   (arturopala/encalmo, CircularSilos.scala, ParticulateSolid.scala) [V]; docs/models.md
//   "EN 1991-4 on vertical walls".
// - Intermediate/squat filling (h_o, n, Y_R, z_V): Dlubal knowledge base 001450 [V]; the
//   same expressions are in Thanheiser's sandTES Silo class [V]; en1991_4_test.cpp
//   reproduces Dlubal's printed z_o, h_o and p_vf.
// - Intermediate discharge factors C_h = 1 + 0.15 C_S, C_w = 1 + 0.1 C_S, C_S = h_c/d_c - 1
//   (EN 5.3.2.1): sandTES [V] (an implementation independent of encalmo). They join the
//   slender values 1.15/1.10 at h_c/d_c = 2 and the squat value 1 at h_c/d_c = 1.
// - C_pe = 0.272 C_op (h_c/d_c - 1 + E) for h_c/d_c <= 1.2: sandTES [V] only (one source).
// - K_m = 1.1 (1 - sin phi_im) when K is not measured: EN 4.2.2(5) [M] (docs/models.md);
//   it gives 0.453 for phi_im = 36 deg against Table E.1's 0.45 for sand.
#include "silo/core/en1991_4.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "silo/core/enum_names.hpp"
#include "silo/core/error.hpp"
#include "silo/core/janssen.hpp"

namespace silo {
namespace {

constexpr double kPi = 3.14159265358979323846;
double rad(double deg) { return deg * kPi / 180.0; }

[[noreturn]] void fail(const char* key, double value, const char* range) {
  std::ostringstream os;
  os << "en1991_4: " << key << " = " << value << " is out of range (allowed: " << range << ")";
  throw InputError(os.str());
}

void check(const EnSolid& s) {
  if (!(s.unit_weight > 0.0)) fail("unit_weight", s.unit_weight, "> 0 N/m^3");
  if (!(s.phi_im_deg > 0.0 && s.phi_im_deg < 90.0)) fail("phi_im_deg", s.phi_im_deg, "0-90 deg");
  if (!(s.phi_r_deg >= 0.0 && s.phi_r_deg < 90.0)) fail("phi_r_deg", s.phi_r_deg, "0-90 deg");
  // K_m >= 1 (a passive state) is unusual but valid on vertical walls.
  if (!std::isfinite(s.k_m)) fail("k_m", s.k_m, "finite (<= 0: from phi_im)");
  if (!(s.mu_m > 0.0)) fail("mu_m", s.mu_m, "> 0");
  if (!(s.a_k >= 1.0)) fail("a_k", s.a_k, ">= 1");
  if (!(s.a_mu >= 1.0)) fail("a_mu", s.a_mu, ">= 1");
  if (!(s.a_phi >= 1.0)) fail("a_phi", s.a_phi, ">= 1");
  if (!(s.c_op >= 0.0)) fail("c_op", s.c_op, ">= 0");
}

void check(const EnGeometry& g) {
  if (!(g.h_c > 0.0)) fail("h_c", g.h_c, "> 0 m");
  if (!(g.d_c > 0.0)) fail("d_c", g.d_c, "> 0 m");
  if (!(g.hydraulic_radius > 0.0)) fail("hydraulic_radius", g.hydraulic_radius, "> 0 m");
  if (!(g.eccentricity_fill >= 0.0)) fail("eccentricity_fill", g.eccentricity_fill, ">= 0 m");
  if (!(g.eccentricity_outlet >= 0.0)) fail("eccentricity_outlet", g.eccentricity_outlet, ">= 0 m");
}

}  // namespace

std::string slenderness_name(SlendernessClass c) {
  static constexpr std::array<std::string_view, 4> kNames{"slender", "intermediate", "squat", "retaining"};
  return std::string(enum_name(kNames, c));
}

SlendernessClass classify_slenderness(double h_c, double d_c) {
  if (!(h_c > 0.0)) fail("h_c", h_c, "> 0 m");
  if (!(d_c > 0.0)) fail("d_c", d_c, "> 0 m");
  const double r = h_c / d_c;
  if (r >= 2.0) return SlendernessClass::kSlender;
  if (r > 1.0) return SlendernessClass::kIntermediate;
  if (r > 0.4) return SlendernessClass::kSquat;
  return SlendernessClass::kRetaining;
}

double EnSolid::mean_k() const {
  if (k_m > 0.0) return k_m;
  return 1.1 * (1.0 - std::sin(rad(phi_im_deg)));  // EN 4.2.2(5)
}

std::string load_case_name(EnLoadCase c) {
  static constexpr std::array<std::string_view, 3> kNames{"max_normal_pressure", "max_wall_friction",
                                                          "max_vertical_load"};
  return std::string(enum_name(kNames, c));
}

EnCharacteristic characteristic_values(const EnSolid& s, EnLoadCase c) {
  check(s);
  const double km = s.mean_k();
  const double k_u = s.a_k * km, k_l = km / s.a_k;
  const double mu_u = s.a_mu * s.mu_m, mu_l = s.mu_m / s.a_mu;
  const double phi_u = s.a_phi * s.phi_im_deg, phi_l = s.phi_im_deg / s.a_phi;
  switch (c) {
    case EnLoadCase::kMaxNormalPressure:
      return {k_u, mu_l, phi_l};
    case EnLoadCase::kMaxWallFriction:
      return {k_u, mu_u, phi_l};
    case EnLoadCase::kMaxVerticalLoad:
      return {k_l, mu_l, phi_u};
  }
  return {km, s.mu_m, s.phi_im_deg};
}

EnPressures en_filling_pressures(const EnSolid& s, const EnGeometry& g, EnLoadCase c, double z, bool plane) {
  check(g);
  if (!(z >= 0.0)) fail("z", z, ">= 0 m below the equivalent surface");
  const EnCharacteristic v = characteristic_values(s, c);
  const SlendernessClass cls = classify_slenderness(g.h_c, g.d_c);
  EnPressures out;
  if (cls == SlendernessClass::kSlender) {
    // EN 5.2.1.1 (eq. 5.1-5.6): Janssen with the load case's K and mu.
    JanssenParams j;
    j.unit_weight = s.unit_weight;
    j.k = v.k;
    j.mu = v.mu;
    j.hydraulic_radius = g.hydraulic_radius;
    out.p_v = janssen_vertical_stress(j, z);
    out.p_h = v.k * out.p_v;
    out.p_w = v.mu * out.p_h;
    return out;
  }
  if (cls == SlendernessClass::kRetaining) {
    std::ostringstream os;
    os << "en1991_4: h_c/d_c = " << g.h_c / g.d_c
       << " is a retaining silo (EN 5.4), not implemented (allowed: h_c/d_c > 0.4)";
    throw InputError(os.str());
  }
  // EN 5.3.1.1 (eq. 5.71-5.80), as in the Dlubal worked example 001450 (en1991_4_test.cpp).
  const double tan_r = std::tan(rad(s.phi_r_deg));
  const double h_o = (plane ? 0.25 : 1.0 / 6.0) * g.d_c * tan_r;
  const double z_o = g.hydraulic_radius / (v.k * v.mu);
  const double p_ho = s.unit_weight * v.k * z_o;
  const double n = -(1.0 + tan_r) * (1.0 - h_o / z_o);
  if (z <= h_o) return out;  // above the highest wall contact: no wall pressure
  const double y_r = 1.0 - std::pow((z - h_o) / (z_o - h_o) + 1.0, n);
  const double z_v = h_o - (z_o - h_o - std::pow(z + z_o - 2.0 * h_o, n + 1.0) / std::pow(z_o - h_o, n)) / (n + 1.0);
  out.p_h = p_ho * y_r;
  out.p_w = v.mu * out.p_h;
  out.p_v = s.unit_weight * z_v;
  return out;
}

EnDischargeFactors discharge_factors(double h_c, double d_c) {
  switch (classify_slenderness(h_c, d_c)) {
    case SlendernessClass::kSlender:
      return {1.15, 1.10};
    case SlendernessClass::kIntermediate: {
      const double c_s = h_c / d_c - 1.0;
      return {1.0 + 0.15 * c_s, 1.0 + 0.1 * c_s};
    }
    case SlendernessClass::kSquat:
    case SlendernessClass::kRetaining:
      return {1.0, 1.0};
  }
  return {1.0, 1.0};
}

EnPressures en_discharge_pressures(const EnSolid& s, const EnGeometry& g, EnLoadCase c, double z, bool plane) {
  EnPressures p = en_filling_pressures(s, g, c, z, plane);
  const EnDischargeFactors f = discharge_factors(g.h_c, g.d_c);
  p.p_h *= f.c_h;  // EN eq. 5.16/5.17 (slender), 5.82/5.83 (intermediate)
  p.p_w *= f.c_w;
  return p;  // the vertical stress is not magnified
}

EnPatchLoad en_patch_load(const EnSolid& s, const EnGeometry& g) {
  check(s);
  check(g);
  const double r = g.h_c / g.d_c;
  const double growth = 1.0 - std::exp(-1.5 * (r - 1.0));
  const double e_f = 2.0 * g.eccentricity_fill / g.d_c;
  const double e_e = 2.0 * std::max(g.eccentricity_fill, g.eccentricity_outlet) / g.d_c;
  EnPatchLoad out;
  out.c_pf = std::max(0.0, 0.21 * s.c_op * (1.0 + 2.0 * e_f * e_f) * growth);
  out.c_pe = r > 1.2 ? 0.42 * s.c_op * (1.0 + 2.0 * e_e * e_e) * growth : 0.272 * s.c_op * (r - 1.0 + e_e);
  out.c_pe = std::max(0.0, out.c_pe);
  out.band_height = kPi * g.d_c / 16.0;
  const EnCharacteristic v = characteristic_values(s, EnLoadCase::kMaxNormalPressure);
  const double z_o = g.hydraulic_radius / (v.k * v.mu);
  out.depth = std::min(z_o, 0.5 * g.h_c);
  return out;
}

}  // namespace silo
