#include "design_schema.hpp"
#include "pipeline.hpp"
#include "runners.hpp"
#include "silo/calibration/calibration_schema.hpp"
#include "silo/dem/dem_schema.hpp"
#include "silo/fem/fem_schema.hpp"

namespace silo::cli {

// The explicit registry of every module's keys (none registers itself): built once, on first use.
const Schema& full_schema() {
  static const Schema schema = [] {
    Schema s;
    add_core_schema(s);
    dem::add_dem_schema(s);
    fem::add_fem_schema(s);
    calibration::add_calibration_schema(s);
    add_pipeline_schema(s);
    add_design_schema(s);
    return s;
  }();
  return schema;
}

}  // namespace silo::cli
