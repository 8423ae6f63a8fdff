#include "castaway/scenario/compare.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

namespace castaway {

std::vector<Scenario> randomized_scenarios(const Scenario& base, int count, std::uint64_t seed) {
  if (count < 0 || count > kMaxRandomVariants)
    throw std::invalid_argument("random variants: must be an integer in [0, " +
                                std::to_string(kMaxRandomVariants) + "] (got " + std::to_string(count) + ")");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Grid& g = base.grid;
  const double cx = 0.5 * (g.x_min + g.x_max()), cy = 0.5 * (g.y_min + g.y_max());
  const double qx = 0.25 * 0.5 * (g.x_max() - g.x_min), qy = 0.25 * 0.5 * (g.y_max() - g.y_min);
  std::vector<Scenario> out;
  for (int k = 1; k <= count; ++k) {
    Scenario s = base;
    s.name = base.name + "-random-" + std::to_string(k);
    double mx = cx, my = cy, sigma = 0.25 * std::min(qx, qy) * 4.0 / 3.0;
    if (auto* p = std::get_if<GaussianPrior>(&s.prior)) {
      p->mean = {p->mean[0] + qx * (2.0 * unit(rng) - 1.0), p->mean[1] + qy * (2.0 * unit(rng) - 1.0)};
      const double f = 0.6 + unit(rng);
      for (double& c : p->covariance) c *= f * f;
      mx = p->mean[0];
      my = p->mean[1];
      sigma = std::sqrt(0.5 * (p->covariance[0] + p->covariance[2]));
    }
    const double r = sigma * (1.0 + unit(rng)), a = 2.0 * std::numbers::pi * unit(rng);
    const double margin = g.cell_size;
    s.start.x = std::clamp(mx + r * std::cos(a), g.x_min + margin, g.x_max() - margin);
    s.start.y = std::clamp(my + r * std::sin(a), g.y_min + margin, g.y_max() - margin);
    s.start.heading = std::numbers::pi * (2.0 * unit(rng) - 1.0);
    if (!s.vehicles.empty()) {
      // A team keeps its formation about the datum (and so its separation): moved with the prior's
      // mean and turned about it by the angle a; left where it was if that leaves the grid.
      const double bx =
          std::get_if<GaussianPrior>(&base.prior) ? std::get<GaussianPrior>(base.prior).mean[0] : mx;
      const double by =
          std::get_if<GaussianPrior>(&base.prior) ? std::get<GaussianPrior>(base.prior).mean[1] : my;
      std::vector<VehicleSpec> moved = s.vehicles;
      bool inside = true;
      for (VehicleSpec& v : moved) {
        const double dx = v.start.x - bx, dy = v.start.y - by;
        v.start.x = mx + dx * std::cos(a) - dy * std::sin(a);
        v.start.y = my + dx * std::sin(a) + dy * std::cos(a);
        v.start.heading = std::remainder(v.start.heading + a, 2.0 * std::numbers::pi);
        inside = inside && v.start.x >= g.x_min + margin && v.start.x <= g.x_max() - margin &&
                 v.start.y >= g.y_min + margin && v.start.y <= g.y_max() - margin;
      }
      if (inside) s.vehicles = std::move(moved);
    }
    if (auto* w = std::get_if<WindDrift>(&s.motion.model))
      w->direction_mean = std::numbers::pi * (2.0 * unit(rng) - 1.0);
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<ComparisonRow> compare_planners(const std::vector<Scenario>& scenarios,
                                            const std::vector<std::string>& planners,
                                            const TrialOptions& trials,
                                            const std::function<void(const std::string&)>& progress) {
  std::vector<ComparisonRow> rows;
  for (const auto& base : scenarios)
    for (const auto& name : planners) {
      const Scenario s = with_named_planner(base, name);
      if (progress) progress(s.name);
      PreparedScenario p = prepare(s);
      p.problem.options.snapshot_times.clear();  // the comparison draws no beliefs
      ComparisonRow row;
      row.scenario = base.name;
      row.planner = name;
      row.mission = run_mission(p.problem, *p.planner);
      const Evaluation e = evaluate_mission(p.problem, row.mission, trials);
      for (double t : s.report_times) {
        const std::size_t k = e.scan_at(t);
        row.times.push_back(e.time[k]);
        row.predicted.push_back(e.predicted[k]);
        row.empirical.push_back(e.empirical[k]);
        row.lower.push_back(e.lower[k]);
        row.upper.push_back(e.upper[k]);
      }
      row.restricted_mttd_empirical = e.restricted_mttd_empirical;
      row.restricted_mttd_standard_error = e.restricted_mttd_standard_error;
      row.compute_per_simulated_second = row.mission.wall_seconds / s.duration;
      rows.push_back(std::move(row));
    }
  return rows;
}

}  // namespace castaway
