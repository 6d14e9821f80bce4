#pragma once
/// Lade's (1977) double-hardening model for cohesionless soil: a collapse cap and an expansive
/// (conical, curved) yield surface, each hardening with its own plastic work, non-associated
/// flow on the expansive surface, Janbu elasticity. The equations, the readings chosen and the
/// return mapping are described at the top of fem/src/lade.cpp and in docs/models.md.
#include <memory>
#include <string>

#include "silo/fem/material.hpp"

namespace silo::fem {

/// The constants of Lade (1977), dimensionless unless stated. The elasticity (K_ur = N, n,
/// p_a, nu) is the ElasticLaw's. No defaults: a scene must give every one.
struct LadeParameters {
  std::string name;                    ///< a material file's `name` (fem/lade_file.hpp); "" from scene keys
  double collapse_modulus = 0.0;       ///< C (the benchmark's C_c): W_c = C p_a (f_c/p_a^2)^p
  double collapse_exponent = 0.0;      ///< p
  double eta1 = 0.0;                   ///< f_p at failure, f_p = (I1^3/I3 - 27)(I1/p_a)^m
  double yield_exponent = 0.0;         ///< m
  double potential_s = 0.0;            ///< S in eta_2 = S f_p + R sqrt(sigma_3/p_a) + t
  double potential_r = 0.0;            ///< R
  double potential_t = 0.0;            ///< t
  double hardening_alpha = 0.0;        ///< alpha in q = alpha + beta S (S = f_p/eta_1)
  double hardening_beta = 0.0;         ///< beta
  double peak_work_coefficient = 0.0;  ///< P in W_peak = P p_a (sigma_3/p_a)^l
  double peak_work_exponent = 0.0;     ///< l
  /// Pa, >= 0: every principal stress is shifted by it before the invariants are formed (a
  /// tensile strength, as Kim & Lade 1988 add "a p_a"); 0 is Lade (1977) as published.
  double attraction = 0.0;
};

/// A constant out of its range, as the key suffix (e.g. "hardening_beta") and the allowed range;
/// empty key when all are valid. Checks the ranges a scene's schema also checks and the cross
/// conditions the hardening law needs (q > 0 and a monotonic curve f_p(W_p) before its peak).
struct LadeParameterError {
  std::string key;
  std::string allowed;
};
LadeParameterError lade_parameter_error(const LadeParameters& p);

/// Throws InputError if lade_parameter_error finds a constant out of range.
std::unique_ptr<Material> make_lade(const ElasticLaw& law, const LadeParameters& p);

/// The expansive hardening curve in the variable t = (W_p / W_peak)^(1/alpha): the stress level
/// S = f_p / eta_1, from S^q = x e^(1 - x), x = t^alpha, q = alpha + beta S (Lade 1977), held at
/// 1 from the peak on (t >= 1). `slope` receives dS/dt when not null.
double lade_stress_level(double t, double alpha, double beta, double* slope = nullptr);

}  // namespace silo::fem
