#pragma once
/// The "design" scene kind (`silo design DESIGN.toml`): a family of silos swept over their
/// geometry with one calibrated material, each case's FEM filling and discharge run beside the
/// EN 1991-4 and slice-method loads of the same geometry (docs/design.md).
#include "silo/core/schema.hpp"

namespace silo::cli {

/// Declares the "design" scene kind and its keys.
void add_design_schema(Schema& schema);

}  // namespace silo::cli
