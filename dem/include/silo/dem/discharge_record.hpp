#pragma once
/// What a silo discharge reports (docs/benchmark.md "What every run reports"), recorded at each
/// sample of dem::discharge and reduced once for every caller: the series of the whole
/// discharge (mass through the outlet, porosity, surface, flow channel, wall force), the flow
/// rates, and at each instant the wall pressure, its change from the filled state, the
/// velocity field and the flow channel, averaged over the instant's window.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "silo/dem/dem_options.hpp"
#include "silo/dem/discharge.hpp"
#include "silo/dem/discharge_run_options.hpp"
#include "silo/dem/engine.hpp"
#include "silo/dem/filled_state.hpp"
#include "silo/dem/filled_walls.hpp"
#include "silo/dem/flow_diagnostics.hpp"
#include "silo/dem/probes.hpp"
#include "silo/dem/wall_profiles.hpp"

namespace silo::dem {

/// One entry per sample, t from the opening of the gate.
struct DischargeSeries {
  std::vector<double> t;                           ///< s
  std::vector<double> passed_mass;                 ///< kg/m that has passed the outlet plane
  std::vector<double> passed_solid_area;           ///< m^2/m of disc area, likewise
  std::vector<double> particles;                   ///< discs still in the engine
  std::vector<double> porosity;                    ///< of the discs above the outlet (porosity_above_outlet)
  std::vector<double> repose_deg;                  ///< top surface (crater < 0)
  std::vector<double> transition_height;           ///< effective transition, m (NaN: none)
  std::vector<double> transition_height_relative;  ///< of the relative flow channel, m (NaN: none)
  /// Downward speed of the centre line at the probe heights (velocity waves), one series each.
  std::vector<double> probe_fractions;                                ///< of the filled surface height
  std::vector<double> probe_heights;                                  ///< m
  std::vector<std::vector<double>> centre_descent;                    ///< [probe][sample], m/s
  std::vector<double> flowing_fraction, flowing_area, stagnant_area;  ///< flow channel
  std::vector<double> wall_normal_force;                              ///< mean of the two vertical walls' total, N/m
};

/// Porosity of the discs above the outlet level (z > 0) in the fill's area below its mean
/// surface: the falling discs between the outlet and the removal line have left the silo.
/// The area is fill_extent's; 0 when it is empty.
double porosity_above_outlet(const Particles& p, const FillExtent& extent);

/// The samples of one instant's window [t, t + profile_window): wall forces, the velocity
/// field summed cell by cell over the samples that hold discs, and at its first sample the fill's
/// extent (surface, unit weight) and the discs (the slices' weight; the instant's particles).
struct InstantWindow {
  double t = 0.0;  ///< s after the gate opened
  int samples = 0;
  bool done = false;
  WallSnapshots walls;
  std::vector<double> vx_sum, vz_sum, samples_with_discs;  ///< per cell
  VelocityField last;                                      ///< the grid (and the last sample's field)
  SurfaceProfile surface;
  FillExtent extent;
  Particles discs;
};

/// The observer of dem::discharge: records the series and fills the instants' windows.
class DischargeRecorder {
 public:
  /// The velocity grid covers the silo's width and 1.1 times the filled surface height; the
  /// centre line's descent is recorded at a quarter, half and three quarters of that height.
  DischargeRecorder(const DischargeRunOptions& d, const DemOptions& o, double filled_surface_height);
  void record(const Engine& engine, const DischargeSample& sample);
  /// The same from a state of either engine (probes.hpp ProbeState).
  void record(const ProbeState& state, const DischargeSample& sample);
  const DischargeSeries& series() const { return series_; }
  const std::vector<InstantWindow>& windows() const { return windows_; }

 private:
  void record_centre_descent(const VelocityField& field);
  void add_to_windows(const ProbeState& state, const WallForces& left, const WallForces& right,
                      const VelocityField& field, const FillExtent& extent, double t);
  DischargeRunOptions d_;
  SiloGeometry silo_;
  double surface_bin_ = 0.2;  ///< m
  double x0_ = 0.0;           ///< left edge of the velocity grid, m
  int nx_ = 1, nz_ = 1;
  DischargeSeries series_;
  std::vector<InstantWindow> windows_;
};

/// Flow rates along the series: the passed quantity's backward difference over the last
/// rate_window; the bulk area rate is the solid area rate / `solid_fraction` (0 if that is not
/// positive).
struct FlowRateSeries {
  std::vector<double> mass, solid_area, bulk_area;  ///< kg/s/m, m^2/s/m, m^2/s/m
};
FlowRateSeries flow_rate_series(const DischargeSeries& s, double rate_window, double solid_fraction);

/// The steady rates of the whole discharge (steady_flow_rate, discharge.hpp).
struct SteadyFlowRate {
  double mass = 0.0, solid_area = 0.0, bulk_area = 0.0;
};
SteadyFlowRate steady_flow_rates(const DischargeSeries& s, double solid_fraction);

/// The filled state a discharge is compared with.
struct FilledReference {
  WallPressureProfile left_cg, right_cg, mean_cg;  ///< empty without wall pressure probes
  double surface_height = 0.0;                     ///< H0, m
  double porosity = 0.0;
};

/// One instant, reduced from its window.
struct InstantReport {
  double t = 0.0;
  VerticalWallPressure walls;
  std::vector<double> left_change, right_change, mean_change;  ///< p(t) - p(filled), Pa
  std::vector<double> friction_ratio;                          ///< shear / normal along walls.mean_cg
  /// p_h / sigma_v along walls.mean_cg, whose vertical is the slice equilibrium's
  /// (slice_vertical_stress): quasi-static, it leaves out the column's inertia, which is small
  /// where the descent is steady (away from the outlet and the opening's first waves).
  std::vector<double> lateral_ratio;
  std::optional<FilledJanssenFit> janssen;  ///< the Janssen curve refitted to the instant's profile
  Particles discs;                          ///< at the instant (the window's first sample)
  /// Mean over the heights inside the filled profile and below the filled surface of the
  /// change, and the ratio of the sums of p(t) and p(filled) there (0 without such heights).
  double mean_pressure_change = 0.0, pressure_ratio = 0.0;
  std::optional<HopperWallPressure> hopper;
  VelocityField velocity;    ///< mean over the window's samples
  std::vector<double> zone;  ///< per cell: 1 flowing, 0 stagnant, -1 no discs
  FlowChannel channel;
  FlowChannel relative_channel;  ///< relative_flow_channel of the window's mean field
  DescentProfile descent;        ///< wall against centre-line descent, row by row
  SurfaceProfile surface;        ///< at the window's first sample
  /// The first sample of the series at or after t (for the rate, porosity and repose there).
  std::optional<std::size_t> sample;
};
/// `w` must hold at least one sample.
InstantReport reduce_instant(const InstantWindow& w, const DischargeSeries& s, const FilledReference& filled,
                             const DischargeRunOptions& d, const DemOptions& o);

/// Group names of an instant ("t_0.2", "t_1") and scalar-name suffixes ("t0p2", "t1").
std::string instant_label(double t);
std::string instant_key(double t);

}  // namespace silo::dem
