#pragma once
/// The FEM engine's model version (the rule: silo/core/model_version.hpp): elements, material
/// laws, the wall interface, the fill and discharge solvers of fem/, and what the FEM runner
/// (workflows/src/run_fem.cpp) derives from them.
namespace silo::fem {

inline constexpr const char* kModelVersion = "fem/7";

}  // namespace silo::fem
