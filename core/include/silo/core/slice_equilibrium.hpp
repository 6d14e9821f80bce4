#pragma once
/// Vertical equilibrium of a slice-method solution (slice_method.hpp), the balance the method
/// must keep (docs/models.md, "The slice method along any wall"): the weight of the fill and the
/// surcharge on its surface against the base force and the wall support, per metre (plane) or in
/// total (axisymmetric).
#include <string>

#include "silo/core/slice_method.hpp"

namespace silo {

struct SliceEquilibrium {
  double weight = 0.0;          ///< fill plus surcharge, N/m (plane) or N (axisymmetric)
  double base_force = 0.0;      ///< sigma_v A at the lowest point of the profile
  double wall_support = 0.0;    ///< vertical components of the wall normal and friction tractions
  double relative_error = 0.0;  ///< |weight - base_force - wall_support| / weight
  bool ok = true;               ///< false: the dense re-solve failed (message says why)
  std::string message;
};

/// The balance of a filling profile `r` over the wall of `o`, by the trapezoid rule over the
/// profile's points: each wall supports p_n tan(beta) + tau per unit height (its normal and
/// friction tractions projected on the vertical over ds = dz / cos(beta), beta from the
/// vertical, positive where the silo narrows downward), the fill weighs gamma A(z). Its
/// quadrature error is O(dz^2 / z0^2) with z0 the Janssen depth R / (K mu).
SliceEquilibrium slice_equilibrium(const SliceOptions& o, const SliceResult& r);

/// Solves `o` again on enough points that the quadrature error of slice_equilibrium stays far
/// below the solver's tolerance even where the profile is coarse or z0 is tiny (very rough
/// walls): 40 points per z0 over the fill, between 2001 and 200001. Only for filling: in
/// discharge the profile's wall pressures carry C_h and C_w, which sigma_v does not, so no
/// balance holds (an InvariantError, SILO_ASSERT).
SliceEquilibrium check_slice_equilibrium(const SliceOptions& o);

}  // namespace silo
