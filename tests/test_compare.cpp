#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "castaway/scenario/compare.hpp"

using namespace castaway;

TEST(Compare, RandomisedScenariosAreReproducibleAndValid) {
  const Scenario base = paper_scenario();
  const auto a = randomized_scenarios(base, 5, 11), b = randomized_scenarios(base, 5, 11);
  const auto c = randomized_scenarios(base, 5, 12);
  ASSERT_EQ(a.size(), 5u);
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].start.x, b[k].start.x);
    EXPECT_EQ(std::get<GaussianPrior>(a[k].prior).mean, std::get<GaussianPrior>(b[k].prior).mean);
    EXPECT_TRUE(a[k].grid.contains(a[k].start.x, a[k].start.y));
    EXPECT_NE(a[k].start.x, c[k].start.x);
    EXPECT_NO_THROW((void)prepare(a[k]));  // the prior keeps mass on the grid
  }
}

TEST(Compare, EveryPlannerOnEveryScenario) {
  Scenario base = paper_scenario();
  base.duration = 60.0;
  base.report_times = {30.0, 60.0};
  base.snapshot_times = {60.0};  // within the mission, as a file must give them
  std::vector<Scenario> scenarios{base};
  const auto extra = randomized_scenarios(base, 1, 3);
  scenarios.insert(scenarios.end(), extra.begin(), extra.end());
  TrialOptions t;
  t.trials = 500;
  const auto rows = compare_planners(scenarios, {"greedy", "expanding_square", "random_walk"}, t);
  ASSERT_EQ(rows.size(), 6u);
  for (const auto& r : rows) {
    ASSERT_EQ(r.times.size(), 2u);
    EXPECT_EQ(r.times[1], 60.0);
    EXPECT_LE(r.predicted[0], r.predicted[1]);
    EXPECT_GE(r.empirical[1], r.lower[1] - 1e-12);
    EXPECT_GT(r.compute_per_simulated_second, 0.0);
  }
  EXPECT_EQ(rows[0].planner, "greedy");
  EXPECT_EQ(rows[3].scenario, extra[0].name);
  EXPECT_THROW((void)with_named_planner(base, "zigzag"), std::invalid_argument);
}

TEST(Compare, ATeamsRandomisedVariantsKeepItsFormationAboutTheDatum) {
  const Scenario base =
      load_scenario_file(std::string(CASTAWAY_SOURCE_DIR) + "/examples/paper-static-team-opposite.yaml");
  const auto variants = randomized_scenarios(base, 6, 3);
  int moved = 0;
  for (const Scenario& s : variants) {
    ASSERT_EQ(s.vehicles.size(), 2u);
    const auto& a = s.vehicles[0].start;
    const auto& b = s.vehicles[1].start;
    const auto& a0 = base.vehicles[0].start;
    const auto& b0 = base.vehicles[1].start;
    EXPECT_NEAR(std::hypot(a.x - b.x, a.y - b.y), std::hypot(a0.x - b0.x, a0.y - b0.y), 1e-9);
    // About the datum as before: the distances to the new mean are the old ones.
    const auto& mean = std::get<GaussianPrior>(s.prior).mean;
    EXPECT_NEAR(std::hypot(a.x - mean[0], a.y - mean[1]), std::hypot(a0.x, a0.y), 1e-9);
    moved += a.x != a0.x;
    EXPECT_NO_THROW((void)prepare(s));
  }
  EXPECT_GT(moved, 3);
}
