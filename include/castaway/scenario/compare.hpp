#pragma once
//! Planner comparison at scale: planners × scenarios, each flown and checked by Monte Carlo trials.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "castaway/core/evaluation.hpp"
#include "castaway/scenario/scenario.hpp"

namespace castaway {

//! `count` variants of `base`, drawn from `seed`: the prior's mean moved uniformly within a quarter
//! of the grid's half-size, its σ scaled by a factor uniform in [0.6, 1.6] (Gaussian priors), the
//! start placed 1 to 2 σ from the new mean in a uniform direction (kept inside the grid) with a
//! uniform heading, and a wind drift's direction uniform; a team (`vehicles`) keeps its formation
//! about the datum, moved with the mean and turned about it by a uniform angle (left as it was
//! where that would leave the grid). Names end in "-random-<k>".
//! `count` in [0, kMaxRandomVariants], else std::invalid_argument.
[[nodiscard]] std::vector<Scenario> randomized_scenarios(const Scenario& base, int count, std::uint64_t seed);
inline constexpr int kMaxRandomVariants = 10000;

struct ComparisonRow {
  std::string scenario;
  std::string planner;
  std::vector<double> times;               //!< the scenario's report times [s]
  std::vector<double> predicted;           //!< the filter's P at those times
  std::vector<double> empirical;           //!< share of trials detected by then
  std::vector<double> lower, upper;        //!< band of `empirical`
  double restricted_mttd_empirical = 0.0;  //!< E[min(T, end)] [s]
  double restricted_mttd_standard_error = 0.0;
  double compute_per_simulated_second = 0.0;  //!< wall time of the mission / simulated time
  MissionResult mission;
};

//! Flies every planner on every scenario (with_named_planner) and evaluates each with `trials`.
[[nodiscard]] std::vector<ComparisonRow> compare_planners(
    const std::vector<Scenario>& scenarios, const std::vector<std::string>& planners,
    const TrialOptions& trials, const std::function<void(const std::string&)>& progress = {});

}  // namespace castaway
