// Virtual lab plan runner and its forward-model adapter (docs/calibration.md: curves of the
// virtual tests -> Ceres fits -> macro values).
#include "silo/calibration/virtual_lab.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

#include "silo/calibration/bulk_density_fit.hpp"
#include "silo/calibration/fill_loading.hpp"
#include "silo/core/error.hpp"

namespace silo::calibration {

std::vector<std::string> disc_micro_parameter_names() {
  return {"friction", "wall_friction", "rolling_resistance", "stiffness"};
}

void check_disc_micro_parameters(const std::vector<double>& v, const std::string& lab) {
  if (v.size() != 4)
    throw InputError(fmt::format(
        "{}: {} micro parameters (allowed: 4, friction, wall_friction, rolling_resistance, stiffness)", lab, v.size()));
  if (!(v[0] >= 0.0) || !(v[1] >= 0.0) || !(v[2] >= 0.0) || !(v[3] > 0.0))
    throw InputError(
        fmt::format("{}: micro parameters ({}, {}, {}, {}) (allowed: friction, wall_friction, rolling_resistance >= 0, "
                    "stiffness > 0)",
                    lab, v[0], v[1], v[2], v[3]));
}
namespace {

void note_inertia(MacroFitSummary& s, const VirtualLabPlan& plan, double inertial, const std::string& what) {
  s.max_inertial_number = std::max(s.max_inertial_number, inertial);
  if (inertial > plan.max_inertial_number)
    s.warnings.push_back(fmt::format("{}: inertial number {:.3g} above {:.3g}: not quasi-static", what, inertial,
                                     plan.max_inertial_number));
}

}  // namespace

FillReading VirtualLab::fill(const std::vector<double>&, const FillConditions&, std::uint64_t) {
  throw RunError("this virtual lab has no fill test (calibration.fill_test needs model = \"dem_virtual_lab\")");
}

std::string VirtualLabPlan::description() const {
  std::string s = "biaxial[";
  for (double v : confining_stresses) s += fmt::format("{},", v);
  s +=
      fmt::format("] cs_fraction={} peak_window={} hyperbola={} vol={} p_atm={} cohesion={}", biaxial.critical_fraction,
                  biaxial.dilatancy.peak_window_fraction, biaxial.stiffness.hyperbola_fraction_of_peak,
                  biaxial.stiffness.volumetric_fraction_of_peak, biaxial.p_atm, biaxial.mohr_coulomb.fit_cohesion);
  s += fmt::format(" oedometer={} seating={} density_at={} wall[", oedometer_stress, k0.seating_fraction,
                   density_stress);
  for (double v : wall_normal_stresses) s += fmt::format("{},", v);
  s += fmt::format("] steady={} adhesion={} heap={}", wall.steady_fraction, wall.fit_adhesion, heap);
  // Only when on, so that a plan without it keeps its cache entries.
  if (fill)
    s += fmt::format(" fill[drop={} v_in={} flux={}{}]", fill_conditions.drop_height, fill_conditions.inlet_speed,
                     fill_conditions.feed_flux,
                     fill_conditions.silo_fill_height > 0.0
                         ? fmt::format(" loaded_to={}", fill_conditions.silo_fill_height)
                         : std::string());
  return s;
}

namespace {

void check_plan(const VirtualLabPlan& plan) {
  const auto& cs = plan.confining_stresses;
  const std::size_t need = plan.biaxial.mohr_coulomb.fit_cohesion ? 3 : 1;
  if (!cs.empty() && cs.size() < need)
    throw InputError(
        fmt::format("virtual lab: {} confining stresses (allowed: none, or at least 3 "
                    "for the Mohr-Coulomb envelope with cohesion; 1 with c = 0)",
                    cs.size()));
  for (double v : cs)
    if (!(v > 0.0)) throw InputError(fmt::format("virtual lab: confining stress {} Pa (allowed: > 0)", v));
  for (double v : plan.wall_normal_stresses)
    if (!(v > 0.0)) throw InputError(fmt::format("virtual lab: wall normal stress {} Pa (allowed: > 0)", v));
  if (!(plan.oedometer_stress >= 0.0))
    throw InputError(fmt::format("virtual lab: oedometer_stress {} Pa (allowed: >= 0)", plan.oedometer_stress));
  if (!(plan.density_stress >= 0.0) || (plan.oedometer_stress > 0.0 && plan.density_stress > plan.oedometer_stress))
    throw InputError(fmt::format("virtual lab: density_stress {} Pa (allowed: 0 to the oedometer_stress {} Pa)",
                                 plan.density_stress, plan.oedometer_stress));
  if (plan.parallel_tests < 1)
    throw InputError(fmt::format("virtual lab: parallel_tests = {} (allowed: >= 1)", plan.parallel_tests));
}

// The curves of one seed, filled by the tasks.
struct SeedCurves {
  std::vector<BiaxialCurve> biaxial;
  OedometerCurve oedometer;
  std::vector<WallShearCurve> wall;
  double repose = 0.0;
  FillReading fill;
};

struct Task {
  LabTest test;
  std::size_t seed_index, item;
};

// Runs fn(task) for every task on `threads` threads (an atomic work counter: the longest tasks
// are listed first, so they start first). The first exception is rethrown after all threads end.
template <class Fn>
void run_tasks(const std::vector<Task>& tasks, int threads, Fn fn) {
  const int n = std::min<int>(threads, static_cast<int>(tasks.size()));
  if (n <= 1) {
    for (const auto& t : tasks) fn(t);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::mutex m;
  std::exception_ptr error;
  auto work = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= tasks.size()) return;
      try {
        fn(tasks[i]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(m);
        if (!error) error = std::current_exception();
        next = tasks.size();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int k = 0; k < n; ++k) pool.emplace_back(work);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace

std::vector<MacroFitSummary> run_virtual_lab(VirtualLab& lab, const VirtualLabPlan& plan,
                                             const std::vector<double>& micro,
                                             const std::vector<std::uint64_t>& seeds) {
  check_plan(plan);
  const auto& cs = plan.confining_stresses;
  const auto& ws = plan.wall_normal_stresses;
  // Longest first (measured: heap and wall shear cost the most, bench/calibration_dem_results.md).
  std::vector<Task> tasks;
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    if (plan.fill) tasks.push_back({LabTest::kFill, k, 0});
    if (plan.heap) tasks.push_back({LabTest::kHeap, k, 0});
    for (std::size_t i = 0; i < ws.size(); ++i) tasks.push_back({LabTest::kWallShear, k, i});
    if (plan.oedometer_stress > 0.0) tasks.push_back({LabTest::kOedometer, k, 0});
    for (std::size_t i = 0; i < cs.size(); ++i) tasks.push_back({LabTest::kBiaxial, k, i});
  }
  std::vector<SeedCurves> curves(seeds.size());
  for (auto& c : curves) {
    c.biaxial.resize(cs.size());
    c.wall.resize(ws.size());
  }
  run_tasks(tasks, lab.concurrent() ? plan.parallel_tests : 1, [&](const Task& t) {
    auto& c = curves[t.seed_index];
    const auto seed = seeds[t.seed_index];
    switch (t.test) {
      case LabTest::kBiaxial:
        c.biaxial[t.item] = lab.biaxial(micro, cs[t.item], seed);
        break;
      case LabTest::kOedometer:
        c.oedometer = lab.oedometer(micro, plan.oedometer_stress, seed);
        break;
      case LabTest::kWallShear:
        c.wall[t.item] = lab.wall_shear(micro, ws[t.item], seed);
        break;
      case LabTest::kHeap:
        c.repose = lab.repose_angle_deg(micro, seed);
        break;
      case LabTest::kFill:
        c.fill = lab.fill(micro, plan.fill_conditions, seed);
        break;
    }
  });
  std::vector<MacroFitSummary> out;
  for (auto& c : curves) {
    MacroFitSummary s;
    if (!cs.empty()) {
      for (std::size_t i = 0; i < cs.size(); ++i)
        note_inertia(s, plan, c.biaxial[i].inertial_number, fmt::format("biaxial at {} Pa", cs[i]));
      s.biaxial = fit_biaxial_series(c.biaxial, plan.biaxial);
    }
    if (plan.oedometer_stress > 0.0) {
      note_inertia(s, plan, c.oedometer.inertial_number, "oedometer");
      s.oedometer = fit_k0(c.oedometer, plan.k0);
      if (has_bulk_density(c.oedometer))
        s.bulk_density = Estimate{bulk_density_at(c.oedometer, plan.density_stress), 0.0};
    }
    if (!ws.empty()) {
      for (std::size_t i = 0; i < ws.size(); ++i)
        note_inertia(s, plan, c.wall[i].inertial_number, fmt::format("wall shear at {} Pa", ws[i]));
      s.wall = fit_wall_friction(c.wall, plan.wall);
    }
    if (plan.heap) s.repose_deg = Estimate{c.repose, 0.0};
    if (plan.fill) s.fill = c.fill;
    out.push_back(std::move(s));
  }
  return out;
}

MacroFitSummary run_virtual_lab(VirtualLab& lab, const VirtualLabPlan& plan, const std::vector<double>& micro,
                                std::uint64_t seed) {
  return std::move(run_virtual_lab(lab, plan, micro, std::vector<std::uint64_t>{seed}).front());
}

VirtualLabPlan plan_for_outputs(const VirtualLabPlan& full, const std::vector<std::string>& outputs) {
  bool biaxial = false, oedometer = false, wall = false, heap = false, fill = false;
  for (const auto& n : outputs) {
    if (n == "phi_i" || n == "phi_cs" || n == "psi" || n == "poisson" || n == "janbu_number" || n == "janbu_exponent")
      biaxial = true;
    else if (n == "k0" || n == "density")
      oedometer = true;
    else if (n == "phi_w" || n == "phi_w_peak")
      wall = true;
    else if (n == "phi_r")
      heap = true;
    else if (n == "k_fill" || n == "mu_fill" || n == "fill_density" || n == "fill_height" || n == "fill_width" ||
             n == "k_fill_loaded" || n == "fill_transition_stress" || n == "mu_fill_loaded")
      fill = true;
    else if (n != "inertial_number")
      throw InputError(
          fmt::format("virtual lab: output '{}' (allowed: phi_i, phi_cs, psi, poisson, "
                      "janbu_number, janbu_exponent, k0, density, phi_w, phi_w_peak, phi_r, "
                      "k_fill, mu_fill, fill_density, fill_height, fill_width, k_fill_loaded, fill_transition_stress, "
                      "mu_fill_loaded)",
                      n));
  }
  VirtualLabPlan p = full;
  if (!biaxial) p.confining_stresses.clear();
  if (!oedometer) p.oedometer_stress = 0.0;
  if (!wall) p.wall_normal_stresses.clear();
  p.heap = heap && full.heap;
  p.fill = fill && full.fill;
  return p;
}

VirtualLabModel::VirtualLabModel(VirtualLab& lab, VirtualLabPlan plan) : lab_(lab), plan_(std::move(plan)) {
  check_plan(plan_);
  used_.assign(lab_.parameter_names().size(), false);
  auto add = [&](LabTest t) {
    const auto u = lab_.parameters_used(t);
    for (std::size_t i = 0; i < used_.size() && i < u.size(); ++i) used_[i] = used_[i] || u[i];
  };
  if (!plan_.confining_stresses.empty()) add(LabTest::kBiaxial);
  if (plan_.oedometer_stress > 0.0) add(LabTest::kOedometer);
  if (!plan_.wall_normal_stresses.empty()) add(LabTest::kWallShear);
  if (plan_.heap) add(LabTest::kHeap);
  if (plan_.fill) add(LabTest::kFill);
}

std::string VirtualLabModel::identity() const {
  return "virtual-lab/1 {" + lab_.identity() + "} plan {" + plan_.description() + "}";
}

std::vector<std::string> VirtualLabModel::output_names() const {
  std::vector<std::string> n;
  if (!plan_.confining_stresses.empty()) {
    n.insert(n.end(), {"phi_i", "phi_cs", "psi", "poisson"});
    if (plan_.confining_stresses.size() >= 3) n.insert(n.end(), {"janbu_number", "janbu_exponent"});
  }
  if (plan_.oedometer_stress > 0.0) n.insert(n.end(), {"k0", "density"});
  if (!plan_.wall_normal_stresses.empty()) n.insert(n.end(), {"phi_w", "phi_w_peak"});
  if (plan_.heap) n.push_back("phi_r");
  if (plan_.fill) n.insert(n.end(), {"k_fill", "mu_fill", "fill_density", "fill_height", "fill_width"});
  if (plan_.fill && plan_.fill_conditions.silo_fill_height > 0.0)
    n.insert(n.end(), {"k_fill_loaded", "fill_transition_stress", "mu_fill_loaded"});
  n.push_back("inertial_number");
  return n;
}

std::vector<double> VirtualLabModel::outputs_of(const MacroFitSummary& s) const {
  std::vector<double> y;
  y.reserve(12);
  if (s.biaxial) {
    const auto& b = *s.biaxial;
    for (double v :
         {b.peak_envelope.phi_deg.value, b.critical_envelope.phi_deg.value, b.psi_deg.value, b.poisson.value})
      y.push_back(v);
    if (b.has_janbu) {
      y.push_back(b.janbu.modulus_number.value);
      y.push_back(b.janbu.exponent.value);
    }
  }
  if (s.oedometer) {
    y.push_back(s.oedometer->k0_loading.value);
    y.push_back(s.bulk_density ? s.bulk_density->value : 0.0);
  }
  if (s.wall) {
    y.push_back(s.wall->steady.phi_wall_deg.value);
    y.push_back(s.wall->peak.phi_wall_deg.value);
  }
  if (s.repose_deg) y.push_back(s.repose_deg->value);
  if (s.fill)
    y.insert(y.end(), {s.fill->lateral_ratio, s.fill->wall_friction, s.fill->bulk_density, s.fill->surface_height,
                       s.fill->column_width});
  if (s.fill && plan_.fill_conditions.silo_fill_height > 0.0) {
    const FillLoading f = fit_fill_loading(s.fill->loaded);
    y.insert(y.end(), {f.loaded_ratio, f.transition_stress, s.fill->loaded.back().wall_friction});
  }
  y.push_back(s.max_inertial_number);
  return y;
}

std::vector<double> VirtualLabModel::evaluate(const std::vector<double>& micro, std::uint64_t seed) {
  return evaluate_seeds(micro, {seed}).front();
}

std::vector<std::vector<double>> VirtualLabModel::evaluate_seeds(const std::vector<double>& micro,
                                                                 const std::vector<std::uint64_t>& seeds) {
  auto all = run_virtual_lab(lab_, plan_, micro, seeds);
  std::vector<std::vector<double>> out;
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    out.push_back(outputs_of(all[k]));
    summaries_[{micro, seeds[k]}] = std::move(all[k]);
  }
  return out;
}

std::vector<double> VirtualLabModel::cache_parameters(const std::vector<double>& micro) const {
  auto key = micro;
  for (std::size_t i = 0; i < key.size() && i < used_.size(); ++i)
    if (!used_[i]) key[i] = 0.0;
  return key;
}

const MacroFitSummary* VirtualLabModel::summary(const std::vector<double>& micro, std::uint64_t seed) const {
  const auto it = summaries_.find({micro, seed});
  return it == summaries_.end() ? nullptr : &it->second;
}

}  // namespace silo::calibration
