// Magnitude of the DEM wall pressure, checked independently of the probes' bookkeeping (is the
// lateral ratio K > 1 of the fills a bug?). The raw wall contacts of the engine
// (Engine::wall_contacts, the force of each disc on the wall) are compared with the integral of
// the coarse-grained pressure profile over height bands: the profile must carry exactly the
// force the contacts carry.
//
// The comparison must not depend on the packing. The leak of a band (force of contacts inside
// it that the kernel spreads outside, and the reverse) depends on where the few contacts near
// its edges happen to sit and how much they carry: a 0.3% mismatch on one packing, 23.5% on
// another (bench/dem_results.md, fillskin). So the expected integral is not the force of the
// contacts in the band but each contact's force times the part of its kernel that lies in the
// band, which holds for any packing; what is left is the quadrature of the profile, bounded below
// from the kernel width and the sampling step alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "silo/dem/engine.hpp"
#include "silo/dem/filling.hpp"
#include "silo/dem/probes.hpp"
#include "silo/dem/size_distribution.hpp"
#include "small_silo_fixture.hpp"

namespace silo::dem {
namespace {

// Trapezoid integral of the normal pressure between z1 and z2, the ends interpolated linearly.
double integrate(const WallPressureProfile& p, double z1, double z2) {
  double s = 0.0;
  for (std::size_t k = 1; k < p.size(); ++k) {
    const double a = std::max(z1, p.z[k - 1]), b = std::min(z2, p.z[k]);
    if (b <= a) continue;
    const double h = p.z[k] - p.z[k - 1];
    auto at = [&](double z) { return p.normal[k - 1] + (p.normal[k] - p.normal[k - 1]) * (z - p.z[k - 1]) / h; };
    s += 0.5 * (at(a) + at(b)) * (b - a);
  }
  return s;
}

struct Contact {
  double z, fn;  // height (m) and force into the wall (N per m)
};

// The probe's kernel (probes.hpp): a Gaussian of standard deviation w cut at 3 w and divided by
// its mass within the cut, so that each contact spreads exactly its force. Away from the wall's
// ends, the part of contact c's force that falls in [z1, z2] is
//   (Phi(u2) - Phi(u1)) / (Phi(3) - Phi(-3)),  u = (z - z_c) / w clamped to [-3, 3].
double kernel_share(double zc, double z1, double z2, double w) {
  auto cdf = [](double u) { return 0.5 * std::erfc(-std::clamp(u, -3.0, 3.0) / std::sqrt(2.0)); };
  return (cdf((z2 - zc) / w) - cdf((z1 - zc) / w)) / (cdf(3.0) - cdf(-3.0));
}

// Quadrature error of the trapezoid rule with step h on one contact's kernel, relative to its
// force: the smooth part h^2/12 int |phi''| = (h/w)^2 / 12 * 4 phi(1) (phi'' = (u^2 - 1) phi,
// whose absolute integral over the line is 4 phi(1) = 0.968), plus the two jumps of the cut
// kernel at +-3 w, each phi(3)/w high and misplaced by at most h/2: 2 * (h/2) phi(3) / w.
double quadrature_bound(double h, double w) {
  const double phi = [](double u) { return std::exp(-0.5 * u * u) / std::sqrt(2.0 * std::numbers::pi); }(1.0);
  const double phi3 = std::exp(-4.5) / std::sqrt(2.0 * std::numbers::pi);
  return (h / w) * (h / w) / 12.0 * 4.0 * phi + (h / w) * phi3;
}

// Largest |integral - expected| / allowed over bands of height `band` covering [lo, hi], where
// allowed = quadrature_bound * (force of the contacts whose kernel reaches the band): <= 1
// means the profile carries the contacts' force in every band.
double worst_band_mismatch(const WallPressureProfile& p, const std::vector<Contact>& cs, double lo, double hi,
                           double band, double w, double h) {
  double worst = 0.0;
  for (double z1 = lo; z1 + band <= hi + 1e-12; z1 += band) {
    const double z2 = z1 + band;
    double expected = 0.0, reach = 0.0;
    for (const Contact& c : cs) {
      expected += c.fn * kernel_share(c.z, z1, z2, w);
      if (c.z > z1 - 3 * w && c.z < z2 + 3 * w) reach += std::abs(c.fn);
    }
    if (reach <= 0.0) continue;
    worst = std::max(worst, std::abs(integrate(p, z1, z2) - expected) / (quadrature_bound(h, w) * reach));
  }
  return worst;
}

TEST(WallPressureMagnitude, QuadratureBoundOfTheKernelIsSmall) {
  // Width 4 mm sampled every 0.5 mm: 0.14% of a contact's force; the checks below rest on it.
  EXPECT_LT(quadrature_bound(0.0005, 0.004), 2e-3);
  EXPECT_GT(quadrature_bound(0.0005, 0.004), 1e-3);
}

TEST(WallPressureMagnitude, ProfileCarriesTheForceOfTheRawContacts) {
  const testing::SmallSilo silo = testing::settled_small_silo();
  ASSERT_TRUE(silo.fill.settled);
  const Engine& eng = *silo.engine;
  const SiloGeometry& g = silo.geometry;

  // Raw contacts on the left wall (x = -W/2, from the base up): the disc pushes the wall
  // towards -x.
  std::vector<Contact> left;
  double n_all = 0.0, n_band = 0.0;
  const double z1 = 0.08, z2 = 0.2;
  double n_edge = 0.0;  // contacts whose kernel straddles a band edge (within 3 widths)
  double n_ends = 0.0;  // contacts within 3 widths of the wall's ends
  const double width = 0.004, spacing = 0.0005;
  for (const WallContact& wc : eng.wall_contacts()) {
    if (eng.walls()[static_cast<std::size_t>(wc.segment)].tag != WallTag::kLeft) continue;
    const double fn = -wc.fx;
    ASSERT_GT(fn, 0.0);
    left.push_back({wc.cy, fn});
    n_all += fn;
    if (wc.cy >= z1 && wc.cy <= z2) n_band += fn;
    if (std::abs(wc.cy - z1) < 3 * width || std::abs(wc.cy - z2) < 3 * width) n_edge += fn;
    if (wc.cy < 3 * width || wc.cy > g.height - 3 * width) n_ends += fn;
  }
  ASSERT_GT(left.size(), 20u);
  const WallPressureProfile p = coarse_grained_profile(wall_forces(eng, WallTag::kLeft), width, spacing, "left");
  // Whole wall: the integral equals the sum of the forces up to the quadrature and up to the
  // end correction (the kernel is divided by its mass on the wall at each evaluation point,
  // which does not conserve force exactly for the contacts within 3 widths of an end: the
  // bottom row, which carries the most).
  EXPECT_NEAR(integrate(p, 0.0, g.height), n_all, 2e-3 * n_all + n_ends) << "n_ends / n_all = " << n_ends / n_all;
  // Band: what may leak across its edges is at most the force of the contacts near them.
  EXPECT_NEAR(integrate(p, z1, z2), n_band, 2e-3 * n_band + n_edge) << "n_edge / n_band = " << n_edge / n_band;
  // Those bounds hold for any packing but are wide (the end and edge contacts carry a good part
  // of the force). The scale itself: in every band of one diameter, and over the whole wall
  // away from its ends, the integral equals the kernel-weighted force of the contacts to within
  // the quadrature bound, whatever the packing.
  const double lo = 3 * width, hi = g.height - 3 * width;
  EXPECT_LE(worst_band_mismatch(p, left, lo, hi, hi - lo, width, spacing), 1.0);
  EXPECT_LE(worst_band_mismatch(p, left, lo, hi, 0.01, width, spacing), 1.0);
  EXPECT_LE(worst_band_mismatch(p, left, z1, z2, z2 - z1, width, spacing), 1.0);

  // The check can fail: a pressure 2% too large (a wrong length or normalisation), or read 1 mm
  // too high (a wrong contact point; a tenth of a diameter), is caught on this packing.
  WallForces wrong = wall_forces(eng, WallTag::kLeft);
  for (double& f : wrong.normal) f *= 1.02;
  EXPECT_GT(worst_band_mismatch(coarse_grained_profile(wrong, width, spacing, "x1.02"), left, lo, hi, hi - lo, width,
                                spacing),
            1.0);
  WallForces shifted = wall_forces(eng, WallTag::kLeft);
  for (double& s : shifted.s) s += 0.001;
  EXPECT_GT(
      worst_band_mismatch(coarse_grained_profile(shifted, width, spacing, "+1mm"), left, lo, hi, 0.01, width, spacing),
      1.0);
}

}  // namespace
}  // namespace silo::dem
