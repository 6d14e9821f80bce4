#pragma once
/// A DEM silo scene as a LAMMPS input (GRANULAR package; `silo run --engine lammps`,
/// docs/architecture.md "The LAMMPS engine"). Pure: builds text, runs nothing.
///
/// The mapping (docs/models.md for silo's law; LAMMPS' pair_style granular for theirs):
///  - discs: atom_style sphere in 2D with `set density/disc`, so m = rho pi r^2 per metre and
///    I = m r^2 / 2 (fix nve/sphere disc), as silo's Particles;
///  - normal: `hooke k_n eta` with `limit_damping` (the force is cut at zero, as
///    linear_spring_dashpot.hpp); a constant c_n is `damping velocity` (eta_n = c_n), per-pair
///    damping 2 zeta sqrt(m_eff k_n) is `damping tsuji`, whose eta_n = alpha(e') sqrt(m_eff k_n)
///    with Tsuji et al.'s (1992) polynomial alpha(e'): e' is chosen so that alpha(e') = 2 zeta;
///  - tangential: `linear_history k_t x_gammat mu` with x_gammat = c_t / c_n, the spring reset
///    to the Coulomb cap mu F_n as tangential_spring.hpp;
///  - walls: the vertical walls and the base (with the closed gate) are `fix wall/gran` planes
///    with the wall contact parameters and `contacts` (per-atom force and contact point, what the
///    probes read); a hopper's inclined walls are prisms (`fix wall/gran/region ... contacts`)
///    whose inner faces are the walls; the feed hopper's two walls are thin prisms;
///  - feed: the batches of lammps_feed.hpp, each created where fill_and_settle would place it;
///  - settling: fix halt on the kinetic energy per disc (rotation included, I = m r^2 / 2), checked
///    every dem.settle.check_interval once dem.settle.min_time has passed after the feed;
///  - probes: the filled state is written `dem.probes.average_samples` times over the window
///    of probe_averaging (filled_walls.hpp), with the top disc's height for H0 (LAMMPS knows no
///    mean surface; the window is then a few per cent longer).
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "silo/dem/dem_options.hpp"
#include "silo/dem/discharge_run_options.hpp"
#include "silo/dem/lammps_feed.hpp"

namespace silo::dem {

/// Throws InputError naming the key of what the LAMMPS input cannot express the same way:
/// Hertz-Mindlin, rolling resistance, a tangential damping without normal damping, a per-pair
/// restitution below what Tsuji's polynomial reaches, a fill from a checkpoint or packing, and
/// particle snapshots.
void check_lammps_scene(const DemOptions& o, const DischargeRunOptions& d);

/// The e' of `damping tsuji` whose alpha(e') equals 2 zeta (zeta in (0, 0.636]); throws
/// InputError for a larger zeta (naming `key`).
double tsuji_restitution_for_damping_ratio(double zeta, const std::string& key);

/// The `hooke ... tangential ... damping ... limit_damping` model words for one pair type.
/// `key` names the scene table in errors (dem.contact.pp or dem.contact.pw).
std::string lammps_contact_model(const PairProperties& p, const std::string& key);

/// Names of the files the input writes into its work folder, and the dump columns.
struct LammpsFiles {
  static constexpr const char* kInput = "in.silo";
  static constexpr const char* kFeed = "feed.lmp";
  static constexpr const char* kLog = "log.lammps";
  static constexpr const char* kSettled = "settled.dump";
  static constexpr const char* kDischargeEnd = "discharge_end.txt";  ///< "k_last last_exit" (samples)
  static std::string probe(int k);               ///< the k-th snapshot of the probe window, "probe_<k>.dump"
  static std::string discharge(std::int64_t k);  ///< the discharge's sample k, "discharge_<k>.dump"
};

/// The ID of the fix that stops a LAMMPS run whose fastest disc exceeds dem.safety.speed_limit;
/// LAMMPS' error message names it.
inline constexpr const char* kLammpsSpeedLimitFix = "silo_speed_limit";

/// The walls whose contacts are dumped, in the order of their dump columns.
inline constexpr const char* kLammpsContactWalls[] = {"left", "right", "base", "hopper_left", "hopper_right"};

/// When the discharge is sampled: every `sample_steps` steps (dem.discharge.sample_interval) the
/// flow is checked; a sample is written when its index is a multiple of `stride` (the series,
/// two samples a rate window, so that its flow rate differences whole samples as a built-in
/// run's does) or falls in an instant's window or the rate window before it (every sample there,
/// as the built-in recorder averages them), and at the end.
struct LammpsDischargePlan {
  std::int64_t sample_steps = 1;
  double interval = 0.0;  ///< s between samples
  std::int64_t max_samples = 0, stall_samples = 0, stride = 1;
  /// [first, end) sample of each instant: its rate window before it and its profile window
  std::vector<std::pair<std::int64_t, std::int64_t>> windows;
};
LammpsDischargePlan lammps_discharge_plan(const DischargeRunOptions& d, double dt);

struct LammpsDeck {
  std::string input;  ///< in.silo
  std::string feed;   ///< feed.lmp, included by in.silo
  FeedSchedule schedule;
  std::int64_t feed_steps = 0;  ///< steps of the feed (batches times batch_steps)
  std::optional<LammpsDischargePlan> discharge;
};

/// `o.fill.diameters` and `o.fill.seed` must be set (the runner draws them as for the built-in
/// engine). Calls check_lammps_scene.
LammpsDeck lammps_deck(const DemOptions& o, const DischargeRunOptions& d);

}  // namespace silo::dem
