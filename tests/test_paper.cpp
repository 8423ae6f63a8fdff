// The paper's published numbers (Sect. 4.4), through the same scenario files a user runs.
#include <gtest/gtest.h>

#include <cmath>

#include "castaway/scenario/scenario.hpp"

using namespace castaway;

namespace {
std::string example(const std::string& name) {
  return std::string(CASTAWAY_SOURCE_DIR) + "/examples/" + name;
}
}  // namespace

TEST(Paper, StaticTargetGreedy300s) {
  const Scenario s = load_scenario_file(example("paper-static-greedy.yaml"));
  const MissionResult r = run_scenario(s);
  ASSERT_EQ(r.steps.size(), 300u);
  // Paper: P_120 = 0.59, P_300 = 0.91; accepted bands 0.57–0.65 and 0.89–0.95.
  EXPECT_GE(r.cumulative_pod_at(120), 0.57);
  EXPECT_LE(r.cumulative_pod_at(120), 0.65);
  EXPECT_GE(r.cumulative_pod_at(300), 0.89);
  EXPECT_LE(r.cumulative_pod_at(300), 0.95);
  // The myopic search spirals out (the "scattering effect"): late in the mission the vehicle is
  // farther from the prior mode than it was on its first pass over it.
  double closest = 1e9;
  for (int k = 0; k <= 60; ++k)
    closest = std::min(closest, std::hypot(r.track().poses[k].x, r.track().poses[k].y));
  EXPECT_GT(std::hypot(r.track().poses[300].x, r.track().poses[300].y), 3.0 * closest);
}

TEST(Paper, StaticTarget120sPiecewiseConstantBeatsGreedy) {
  const Scenario greedy_s = load_scenario_file(example("paper-static-120s-greedy.yaml"));
  const Scenario pwc_s = load_scenario_file(example("paper-static-120s-piecewise.yaml"));
  const MissionResult greedy = run_scenario(greedy_s);
  const MissionResult pwc = run_scenario(pwc_s);
  ASSERT_EQ(pwc.steps.size(), 120u);
  EXPECT_EQ(pwc.plans, 1);  // 12 parameters × 10 s cover the whole search: one open-loop plan
  // Paper: greedy 0.59, 12 × 10 s piecewise-constant 0.77 (+29 %).
  EXPECT_GE(pwc.cumulative_pod_at(120), 0.77);
  EXPECT_GT(pwc.cumulative_pod_at(120), 1.2 * greedy.cumulative_pod_at(120));
  for (std::size_t k = 1; k < pwc.track().turn_rates.size(); ++k)
    if (k % 10 != 0) {
      ASSERT_EQ(pwc.track().turn_rates[k], pwc.track().turn_rates[k - 1]);
    }
  // The optimised plan keeps circling the mode instead of scattering: it ends within 1 km of it.
  EXPECT_LT(std::hypot(pwc.track().poses.back().x, pwc.track().poses.back().y), 1000.0);
}

// Issue 14: a plan worth P_120 = 0.79060 exists (it crosses the mode, then orbits it
// counter-clockwise); the optimiser finds it from every seed. The example's filter reads the
// likelihood down to 1e-9: with the 1e-5 window the same basin reports 0.790576.
TEST(Paper, StaticTarget120sPiecewiseConstantReachesTheOrbitPlanFromEverySeed) {
  Scenario s = load_scenario_file(example("paper-static-120s-piecewise.yaml"));
  auto& options = std::get<PiecewiseConstantOptions>(s.planner.options);
  options.threads = 2;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    options.seed = seed;
    const MissionResult r = run_scenario(s);
    EXPECT_GE(r.cumulative_pod_at(120), 0.7906) << "seed " << seed;
  }
}
