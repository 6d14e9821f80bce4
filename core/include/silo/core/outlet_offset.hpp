#pragma once
/// Where an eccentric outlet may lie (geometry.outlet_offset: its centre's distance right of the
/// silo's axis, m): within the base, 0 <= e <= (W - B)/2, and strictly below that limit over a
/// hopper, whose wall on the near side needs a run > 0 (fem/src/mesh.cpp builds it). One rule for
/// the analytic and FEM scene parsers and for the FEM mesh's own library callers.
#include <string>

namespace silo {

/// Empty when `offset` is allowed; otherwise the allowed range in words, for an error message
/// that names geometry.outlet_offset.
std::string outlet_offset_violation(double offset, double width, double outlet_width, bool hopper);

/// The text of a refusal of an eccentric outlet in an axisymmetric (circular) silo.
inline constexpr const char* kOutletOffsetAxisymmetric =
    "0 with geometry.shape = \"axisymmetric\" (a circular silo with an eccentric outlet is not "
    "axisymmetric; allowed with outlet_offset > 0: geometry.shape = \"plane\")";

}  // namespace silo
