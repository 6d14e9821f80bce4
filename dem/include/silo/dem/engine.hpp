#pragma once
/// The 2D disc engine: velocity Verlet over Verlet neighbour lists, with the contact law chosen
/// once per run (a template per law and physics term, so a scene that does not ask for rolling
/// resistance or rotation does not pay for it; docs/architecture.md "Extension points").
///
/// Particles are split into one contiguous chunk per thread. A step is:
///  (A) half kick and drift (Verlet 1967; Swope et al. 1982, velocity form), fused into (C) of
///      the previous step;
///  (B) per chunk, forces on i from its own pairs (j > i) and the walls; the reaction on j is
///      added to j directly when j is in the same chunk, else left in a buffer with the pair;
///  (C) per chunk, the buffered reactions from earlier chunks are gathered in a fixed order,
///      then the second half kick (and the next step's first half kick and drift).
/// No atomics, no allocation in a step, and every sum runs in a fixed order for a given thread
/// count: the same seed and thread count give the same state.
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "silo/dem/neighbor_list.hpp"
#include "silo/dem/pair_properties.hpp"
#include "silo/dem/particles.hpp"
#include "silo/dem/walls.hpp"

namespace silo::dem {

struct EngineConfig {
  double dt = 1e-5;       ///< time step, s (a stated fraction of critical_time_step())
  double gravity = 9.81;  ///< m/s^2, acting along -y
  double skin = 0.002;    ///< Verlet skin, m; usually 0.2 mean diameters
  /// Per-particle reach (NeighborList): particles much faster than the median get a
  /// proportionally wider skin (at most 4 times), so that a falling stream does not set off a rebuild every few
  /// steps. Exact either way (the same contacts and forces; trajectories differ from the
  /// textbook list at rounding level, since lists rebuilt at other steps order the force sums
  /// differently); false: the textbook skin/2 criterion for all.
  bool adaptive_skin = true;
  int threads = 1;
  /// > 0: use only as many of the `threads` as there are multiples of this many particles (at
  /// least one), chosen again at each list rebuild, so that a small scene does not pay the
  /// thread synchronisation of every step; 0: always `threads`. Typical 1000.
  int min_particles_per_thread = 0;
  ContactLaw law = ContactLaw::kLinear;
  bool lock_rotation = false;  ///< true: angular velocities stay 0 (tests, rolling off)
  PairProperties pp;           ///< particle-particle
  PairProperties pw;           ///< particle-wall
  double overlap_warn = 0.1;   ///< overlap / diameter above which a warning is counted
  double overlap_stop = 0.6;   ///< overlap / diameter above which the run stops (RunError)
  double speed_limit = 1e3;    ///< m/s; a faster particle means a blow-up: the run stops
  int check_interval = 100;    ///< steps between the NaN and blow-up checks
  std::string failure_dump;    ///< if set, the state is written there (CSV) before a RunError
};

/// The critical step sqrt(m_min/k_max) (docs/models.md): m_min the smallest particle mass;
/// k_max the largest of the normal and tangential stiffnesses, particle and wall. For
/// Hertz-Mindlin k is the tangent stiffness 2 E* sqrt(R* delta) at delta = overlap_warn d_min.
double critical_time_step(const EngineConfig& c, double m_min, double r_min);

/// One contact with a wall, as probes need it.
struct WallContact {
  std::int32_t particle = 0;
  std::int32_t segment = 0;
  double cx = 0, cy = 0;  ///< contact point, m
  double fx = 0, fy = 0;  ///< force of the particle on the wall, N per m
};

class Engine {
 public:
  Engine(EngineConfig config, std::vector<WallSegment> walls);

  /// Particles may be appended between runs with add_particle; other edits need invalidate().
  const Particles& particles() const { return p_; }
  Particles& mutable_particles() {
    invalidate();
    return p_;
  }
  /// Appends a disc (its force starts as its weight); the lists are rebuilt at the next step.
  std::size_t add_particle(double x, double y, double d, double rho, double vx = 0, double vy = 0);
  void invalidate() { dirty_ = true; }
  void reserve(std::size_t n) { p_.reserve(n); }

  /// Advances `steps` steps. Throws RunError on an overlap beyond overlap_stop, a NaN or a
  /// blow-up, naming the step and the particle.
  void run(std::int64_t steps);

  std::int64_t step() const { return step_; }
  double time() const { return static_cast<double>(step_) * c_.dt; }
  std::int64_t particle_steps() const { return particle_steps_; }
  std::int64_t rebuilds() const { return nl_.builds; }
  /// Threads the engine uses for n particles (config threads and min_particles_per_thread).
  int threads_for(std::size_t n) const;
  const EngineConfig& config() const { return c_; }
  const std::vector<WallSegment>& walls() const { return walls_; }
  std::vector<WallSegment>& mutable_walls() {
    invalidate();
    return walls_;
  }
  /// The walls, for moves that keep the neighbour lists valid: every point of a wall moved by
  /// less than skin/4 in total since the last invalidate() (the lists hold the particle-wall
  /// pairs within s_i + skin/2, and a particle alone closes at most its reach s_i). The
  /// caller keeps count; used by the servo walls of calibration/.
  std::vector<WallSegment>& walls_within_skin() { return walls_; }
  /// Velocity of wall segment k's surface (m/s; default 0, a fixed wall), for a wall its owner
  /// moves between runs (the wall-shear lid of calibration/, carried along with the specimen):
  /// its contacts' normal and tangential velocities are the particle's relative to it, so their
  /// friction and damping see the wall's motion. Not saved by save_checkpoint.
  void set_wall_velocity(std::size_t segment, double vx, double vy);
  /// Friction coefficient of wall segment k's contacts (default: config().pw.mu), for a wall
  /// of another material than the others. Not saved by save_checkpoint.
  void set_wall_friction(std::size_t segment, double mu);
  /// Gravity from the next step on, m/s^2 along -y (>= 0): the virtual lab's fill test raises
  /// it to load a settled column as a taller fill would (calibration/dem_virtual_lab.hpp).
  void set_gravity(double g);

  double kinetic_energy() const;        ///< translational + rotational, J per m
  double gravitational_energy() const;  ///< sum m g y, J per m
  double elastic_energy() const;        ///< normal and tangential springs in contact, J per m
  /// Largest overlap / diameter (smaller diameter of a pair) over the run so far.
  double largest_overlap_fraction() const { return max_overlap_run_; }
  double last_overlap_fraction() const { return max_overlap_step_; }
  std::int64_t warning_steps() const { return warn_steps_; }  ///< steps above overlap_warn
  std::int64_t first_warning_step() const { return first_warn_step_; }

  std::vector<WallContact> wall_contacts() const;
  /// Pairs in the Verlet list (in contact or within the skin).
  std::size_t pair_list_size() const { return nl_.j.size(); }
  /// Number of particle-particle pairs in contact now.
  std::size_t contact_count() const;
  /// Sum of the contact forces on each particle is in particles().fx/fy (weight included).

  /// FNV-1a hash of positions, velocities and angular velocities (bit patterns).
  std::uint64_t state_hash() const;
  void write_csv(const std::string& path) const;

  /// Removes the particles with gone[i] != 0 (discharge: discs that left the silo), keeping the
  /// order of the others and the contact history of the pairs and wall contacts among them.
  /// Returns the number removed. gone.size() must equal particles().size().
  std::size_t remove_particles(const std::vector<char>& gone);

 private:
  friend void save_checkpoint(const Engine&, std::ostream&);
  friend void load_checkpoint(Engine&, std::istream&);
  friend struct CheckpointLayout;
  template <ContactLaw L, bool kRoll, bool kRot>
  void run_impl(std::int64_t steps);
  enum class Kick { kNone, kHalf, kFused };
  template <ContactLaw L, bool kRoll, bool kRot>
  void forces(Kick kick);
  template <bool kRot>
  void kick_drift();
  void rebuild();
  bool rolling() const;  ///< rolling resistance asked for (particle-particle or wall)
  [[noreturn]] void fail(const std::string& what) const;
  void check_health();

  EngineConfig c_;
  std::vector<WallSegment> walls_;
  std::vector<double> wall_mu_;  // friction of the first wall_mu_.size() segments; empty: all pw.mu
  std::vector<double> wall_v_;   // (vx, vy) of the first wall_v_.size() / 2 segments; empty: all fixed
  // Every segment's surface (velocity, friction), filled from the two above at each run(): the
  // kernel reads it without a branch (a fixed wall subtracts 0.0, which leaves the bits as they were).
  struct WallSurface {
    double vx = 0.0, vy = 0.0, mu = 0.0;
  };
  std::vector<WallSurface> wall_surface_;
  Particles p_;
  NeighborList nl_;
  bool dirty_ = true;
  bool forces_valid_ = false;
  std::int64_t step_ = 0;
  std::int64_t particle_steps_ = 0;
  double max_overlap_run_ = 0.0, max_overlap_step_ = 0.0;
  std::int64_t warn_steps_ = 0, first_warn_step_ = -1;
  // Per-thread scratch, padded against false sharing.
  struct alignas(64) ThreadScratch {
    double max_disp2 = 0.0;  ///< max of |dr_i|^2 - s_i^2 (m^2): > 0 means rebuild
    double max_overlap = 0.0;
    std::int32_t worst_i = -1, worst_j = -1;
  };
  std::vector<ThreadScratch> scratch_;
};

}  // namespace silo::dem
