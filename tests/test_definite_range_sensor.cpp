// The definite-range ("cookie-cutter") sensor: its likelihood, its table, its lateral range curve
// against the closed form, and a scenario that flies it.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "castaway/core/definite_range_sensor.hpp"
#include "castaway/core/evaluation.hpp"
#include "castaway/core/patterns.hpp"
#include "castaway/scenario/scenario.hpp"

using namespace castaway;

namespace {

DefiniteRangeSensor sensor(double p, double range) { return DefiniteRangeSensor({p, range}); }

std::string refusal(const DefiniteRangeParameters& p) {
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(DefiniteRangeSensor, DetectsWithProbabilityPInsideItsRangeAndNeverBeyond) {
  const DefiniteRangeSensor s = sensor(0.6, 300.0);
  EXPECT_EQ(s.detection_probability(0.0), 0.6);
  EXPECT_EQ(s.detection_probability(299.999), 0.6);
  EXPECT_EQ(s.detection_probability(300.0), 0.6);
  EXPECT_EQ(s.detection_probability(300.001), 0.0);
  EXPECT_EQ(s.range_below(0.5), 300.0);
  EXPECT_EQ(s.range_below(0.6), 0.0);
  EXPECT_EQ(s.name(), "definite_range");
}

TEST(DefiniteRangeSensor, RefusesParametersOutsideTheirRangesNamingTheKey) {
  EXPECT_EQ(refusal({0.5, 100.0}), "");
  EXPECT_EQ(refusal({1.0, DefiniteRangeParameters::kMaxRange}), "");
  EXPECT_NE(refusal({0.0, 100.0}).find("DefiniteRangeParameters.probability"), std::string::npos);
  EXPECT_NE(refusal({1.5, 100.0}).find("DefiniteRangeParameters.probability"), std::string::npos);
  EXPECT_NE(refusal({std::nan(""), 100.0}).find("DefiniteRangeParameters.probability"), std::string::npos);
  EXPECT_NE(refusal({0.5, 0.0}).find("DefiniteRangeParameters.range"), std::string::npos);
  EXPECT_NE(refusal({0.5, 2e6}).find("DefiniteRangeParameters.range"), std::string::npos);
  EXPECT_THROW(sensor(0.5, -1.0), std::invalid_argument);
}

TEST(DefiniteRangeSensor, ItsTableIsExactInsideTheRangeAndSweepsPTimesTheDisc) {
  const DetectionTable t(sensor(0.6, 300.0));
  EXPECT_EQ(t.window_radius(), 300.0);
  EXPECT_EQ(t.neglected_fraction(), 0.0);
  EXPECT_NEAR(t.sweep_area(), 0.6 * std::numbers::pi * 300.0 * 300.0, 1e-9 * t.sweep_area());
  for (double r : {0.0, 10.0, 150.0, 299.0, 299.99}) EXPECT_EQ(t.detection_probability_sq(r * r), 0.6) << r;
  EXPECT_EQ(t.detection_probability_sq(300.01 * 300.01), 0.0);
}

TEST(DefiniteRangeSensor, LateralRangeCurveMatchesItsClosedForm) {
  const DefiniteRangeSensor s = sensor(0.6, 500.0);
  const DetectionTable t(s);
  const double speed = 50.0, dt = 1.0, spacing = speed * dt;
  // At a chord of 12.5 scan spacings, half the phases see 13 scans and half 12, which the 16
  // phases of the table's curve resolve exactly.
  const double x = std::sqrt(500.0 * 500.0 - std::pow(12.5 * spacing / 2.0, 2));
  const double exact = 1.0 - 0.5 * (std::pow(0.4, 12) + std::pow(0.4, 13));
  EXPECT_NEAR(s.lateral_range_probability(x, speed, dt), exact, 1e-15);
  EXPECT_NEAR(lateral_range(t, speed, dt, x), exact, 1e-12);
  // Elsewhere the 16 phases resolve the share of passes with one scan more to 1/16.
  for (double lateral = 0.0; lateral < 520.0; lateral += 13.0) {
    const double closed = s.lateral_range_probability(lateral, speed, dt);
    const double chord = lateral < 500.0 ? 2.0 * std::sqrt(500.0 * 500.0 - lateral * lateral) : 0.0;
    const double one_more = 0.6 * std::pow(0.4, std::floor(chord / spacing));  // LRC(n + 1) − LRC(n)
    EXPECT_NEAR(lateral_range(t, speed, dt, lateral), closed, one_more / 16.0 + 1e-12) << lateral;
    EXPECT_EQ(lateral_range(t, speed, dt, -lateral), lateral_range(t, speed, dt, lateral));
  }
  EXPECT_EQ(s.lateral_range_probability(500.0, speed, dt), 0.0);
  EXPECT_EQ(lateral_range(t, speed, dt, 700.0), 0.0);
}

TEST(DefiniteRangeSensor, ACertainSensorSweepsTwiceItsRange) {
  // p = 1 with scans much closer than the chord: the IAMSAR rectangle, W = 2R less the sliver
  // near x = R where the chord is shorter than one scan spacing, W = 2 ∫ min(1, 2√(R² − x²)/s) dx.
  const double range = 500.0, speed = 50.0, dt = 1.0;
  const DefiniteRangeSensor s = sensor(1.0, range);
  double closed = 0.0;
  constexpr int kSteps = 200000;
  for (int i = 0; i < kSteps; ++i) {
    const double x = (i + 0.5) * range / kSteps;
    closed += 2.0 * std::min(1.0, 2.0 * std::sqrt(range * range - x * x) / (speed * dt)) * range / kSteps;
  }
  EXPECT_GT(closed, 2.0 * range * 0.999);
  EXPECT_NEAR(sweep_width(DetectionTable(s), speed, dt), closed, 1e-3 * closed);
}

TEST(DefiniteRangeSensor, AScenarioFliesItAndItsTrialsAgreeWithTheFilter) {
  const std::string yaml = R"(name: cookie-cutter
sensor:
  type: definite_range
  probability: 0.5
  range: 200
mission:
  duration: 120
  report_times: [60, 120]
  snapshot_times: [120]
)";
  const Scenario s = parse_scenario(yaml, "cookie.yaml");
  ASSERT_NE(s.sensor.model.get_if<DefiniteRangeParameters>(), nullptr);
  EXPECT_EQ(s.sensor.model.get<DefiniteRangeParameters>().range, 200.0);
  PreparedScenario prepared = prepare(s);
  EXPECT_EQ(prepared.sensor->name(), "definite_range");
  const MissionResult r = run_mission(prepared.problem, *prepared.planner);
  EXPECT_GT(r.cumulative_pod_at(120.0), 0.2);
  TrialOptions t;
  t.trials = 10000;
  // 120 correlated comparisons: 4.5 binomial standard errors leaves a false alarm below 1e-3.
  EXPECT_LT(evaluate_mission(prepared.problem, r, t).largest_z(), 4.5);
}

TEST(DefiniteRangeSensor, AScenarioRefusesItsBadKeysAtTheirLines) {
  const auto error_of = [](const std::string& sensor) {
    try {
      (void)parse_scenario("name: bad\nsensor:\n  type: definite_range\n" + sensor, "bad.yaml");
    } catch (const ScenarioError& e) {
      return std::to_string(e.line()) + " " + e.key() + ": " + e.constraint();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(error_of("  probability: 0\n"), "4 sensor.probability: must be a number in (0, 1] (got 0)");
  EXPECT_EQ(error_of("  range: 0\n"), "4 sensor.range: must be a number in (0, 1e6] (got 0)");
  EXPECT_EQ(error_of("  p_max: 0.5\n").rfind("4 sensor.p_max: unknown key for a definite_range sensor", 0),
            0u)
      << error_of("  p_max: 0.5\n");
}
