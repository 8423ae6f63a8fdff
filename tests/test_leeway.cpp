#include <gtest/gtest.h>

#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "castaway/core/leeway.hpp"
#include "castaway/core/parameter_error.hpp"

using namespace castaway;

// Named, not anonymous: the unity build merges the anonymous namespaces of several test sources.
namespace leeway_test {

const std::string kSharedTable = CASTAWAY_SOURCE_DIR "/../shared/data/leeway/leeway-classes.csv";

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

//! The rows of a CSV file, read independently of the library: a quoted field may hold commas.
std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> fields(1);
    bool quoted = false;
    for (char ch : line) {
      if (ch == '"')
        quoted = !quoted;
      else if (ch == ',' && !quoted)
        fields.emplace_back();
      else
        fields.back() += ch;
    }
    rows.push_back(fields);
  }
  return rows;
}

std::array<double, 2> rotate(std::array<double, 2> v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v[0] - s * v[1], s * v[0] + c * v[1]};
}

//! R C Rᵀ for a covariance {xx, xy, yy}.
std::array<double, 3> rotate(std::array<double, 3> m, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  const double xx = m[0], xy = m[1], yy = m[2];
  return {c * c * xx - 2 * c * s * xy + s * s * yy, c * s * (xx - yy) + (c * c - s * s) * xy,
          s * s * xx + 2 * c * s * xy + c * c * yy};
}

std::string upper(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return s;
}

}  // namespace leeway_test

TEST(LeewayTable, EmbeddedTableEqualsTheSharedCsvParsedIndependently) {
  const auto rows = leeway_test::read_csv(leeway_test::kSharedTable);
  ASSERT_EQ(rows.size(), 86u) << leeway_test::kSharedTable;
  ASSERT_EQ(rows[0][0], "key");
  const std::vector<LeewayClass>& classes = leeway_classes();
  ASSERT_EQ(classes.size(), 85u);
  for (std::size_t k = 0; k < classes.size(); ++k) {
    const auto& f = rows[k + 1];
    ASSERT_EQ(f.size(), 12u) << "row " << k + 1;
    const LeewayClass& c = classes[k];
    SCOPED_TRACE(f[0]);
    EXPECT_EQ(c.key, f[0]);
    EXPECT_EQ(c.id, std::stoi(f[1]));
    std::size_t depth = 0;
    while (depth < f[2].size() && f[2][depth] == '>') ++depth;
    EXPECT_EQ(c.depth, static_cast<int>(depth));
    EXPECT_EQ(c.description, f[2].substr(f[2].find_first_not_of("> ")));
    const std::array<const LeewayCoefficients*, 3> parts = {&c.downwind, &c.right, &c.left};
    for (std::size_t p = 0; p < 3; ++p) {
      EXPECT_DOUBLE_EQ(parts[p]->slope, std::stod(f[3 + 3 * p]) / 100.0);   // % → fraction
      EXPECT_DOUBLE_EQ(parts[p]->offset, std::stod(f[4 + 3 * p]) / 100.0);  // cm/s → m/s
      EXPECT_DOUBLE_EQ(parts[p]->sd, std::stod(f[5 + 3 * p]) / 100.0);      // cm/s → m/s
    }
  }
  // The project's copy is the shared file itself.
  EXPECT_EQ(leeway_test::read_text(CASTAWAY_SOURCE_DIR "/data/leeway-classes.csv"),
            leeway_test::read_text(leeway_test::kSharedTable));
}

TEST(LeewayTable, KeysAndIdsAreUniqueAndInOrder) {
  std::set<std::string> keys;
  std::set<int> ids;
  const auto& classes = leeway_classes();
  for (std::size_t k = 0; k < classes.size(); ++k) {
    keys.insert(leeway_test::upper(classes[k].key));
    ids.insert(classes[k].id);
    EXPECT_EQ(classes[k].id, static_cast<int>(k) + 1);
  }
  EXPECT_EQ(keys.size(), 85u);
  EXPECT_EQ(ids.size(), 85u);
}

TEST(LeewayTable, ConvertsAKnownRowToSi) {
  const LeewayClass& piw = leeway_class("PIW-1");
  EXPECT_EQ(piw.id, 1);
  EXPECT_EQ(piw.depth, 0);
  EXPECT_EQ(piw.description, "Person-in-water (PIW), unknown state (mean values)");  // quoted, commas kept
  EXPECT_DOUBLE_EQ(piw.downwind.slope, 0.0096);
  EXPECT_DOUBLE_EQ(piw.downwind.offset, 0.0);
  EXPECT_DOUBLE_EQ(piw.downwind.sd, 0.12);
  EXPECT_DOUBLE_EQ(piw.right.slope, 0.0054);
  EXPECT_DOUBLE_EQ(piw.right.sd, 0.094);
  EXPECT_DOUBLE_EQ(piw.left.slope, -0.0054);
  const LeewayClass& raft = leeway_class("LIFE-RAFT-DB-18");
  EXPECT_DOUBLE_EQ(raft.downwind.offset, -0.0496);
  EXPECT_DOUBLE_EQ(raft.left.offset, 0.0158);
}

TEST(LeewayTable, SubClassMarkersGiveTheDepth) {
  EXPECT_EQ(leeway_class("LIFE-RAFT-DB-10").depth, 0);
  EXPECT_EQ(leeway_class("LIFE-RAFT-DB-11").depth, 1);
  EXPECT_EQ(leeway_class("LIFE-RAFT-DB-12").depth, 2);
  EXPECT_EQ(leeway_class("LIFE-RAFT-DB-13").depth, 3);
  EXPECT_EQ(leeway_class("LIFE-RAFT-DB-11").description,
            "4-14 person capacity, deep ballast system, canopy (average)");
  EXPECT_EQ(leeway_class("SAILBOAT-3").description, "Sailboat Mono-hull (Dismasted - rudder amidships)");
  EXPECT_EQ(leeway_class("SAILBOAT-5").description, "Sailboat Mono-hull (Bare-masted,  Average)");
  EXPECT_EQ(leeway_class("USCG-RESCUE").description,  // unquoted
            "Survival Craft - USCG Sea Rescue Kit - 3 ballasted life rafts and 300 meter of line");
}

TEST(LeewayLookup, KeysMatchIgnoringCase) {
  const LeewayClass& raft = leeway_class("life-raft-db-11");
  EXPECT_EQ(raft.key, "LIFE-RAFT-DB-11");
  EXPECT_EQ(raft.id, 8);
  EXPECT_EQ(&raft, &leeway_classes()[7]);
  EXPECT_EQ(leeway_class("Sailboat-6B").key, "SAILBOAT-6b");
}

TEST(LeewayLookup, AnUnknownClassNamesTheNearest) {
  try {
    (void)leeway_class("LIFE-RAFT-DB-1");
    FAIL() << "no error";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "LeewayParameters.object_class");
    EXPECT_EQ(
        e.constraint(),
        "unknown object class 'LIFE-RAFT-DB-1'; nearest: LIFE-RAFT-DB-10, LIFE-RAFT-DB-11, LIFE-RAFT-DB-12");
  }
  try {
    (void)leeway_class("sailbaot-1");
    FAIL() << "no error";
  } catch (const ParameterError& e) {
    EXPECT_NE(e.constraint().find("nearest: SAILBOAT-1, "), std::string::npos) << e.constraint();
  }
  LeewayParameters p;
  p.object_class = "RAFT";
  EXPECT_THROW(p.validate(), ParameterError);
}

TEST(LeewayGeometry, Sailboat1DriftsRightAndLeftOfANorthWindByTheTabulatedAmounts) {
  const LeewayClass& boat = leeway_class("SAILBOAT-1");
  const std::array<double, 2> north_wind = {0.0, 10.0};  // blowing towards north at 10 m/s
  const auto right = leeway_velocity(boat, LeewayBranch::right, north_wind);
  const auto left = leeway_velocity(boat, LeewayBranch::left, north_wind);
  EXPECT_NEAR(right[0], 0.0495 * 10.0, 1e-12);  // east of north: +4.95 %
  EXPECT_NEAR(right[1], 0.045 * 10.0, 1e-12);
  EXPECT_NEAR(left[0], -0.0282 * 10.0, 1e-12);  // west of north: −2.82 %
  EXPECT_NEAR(left[1], 0.045 * 10.0, 1e-12);
  EXPECT_GT(right[0], 0.0);
  EXPECT_LT(left[0], 0.0);
}

TEST(LeewayGeometry, RightIsClockwiseFromDownwind) {
  const LeewayClass& piw = leeway_class("PIW-1");
  const auto v = leeway_velocity(piw, LeewayBranch::right, {10.0, 0.0});  // towards east: right is south
  EXPECT_NEAR(v[0], 0.096, 1e-12);
  EXPECT_NEAR(v[1], -0.054, 1e-12);
  const auto w = leeway_velocity(piw, LeewayBranch::right, {0.0, -10.0});  // towards south: right is west
  EXPECT_NEAR(w[0], -0.054, 1e-12);
  EXPECT_NEAR(w[1], -0.096, 1e-12);
}

TEST(LeewayGeometry, LeewayRotatesWithTheWind) {
  const std::array<double, 2> wind = {7.0, -3.0};
  const double speed = std::hypot(wind[0], wind[1]);
  for (const char* key : {"LIFE-RAFT-DB-11", "SAILBOAT-1", "PIW-4", "PIW-2"}) {
    const LeewayClass& c = leeway_class(key);
    for (LeewayBranch b : {LeewayBranch::right, LeewayBranch::left}) {
      // Downwind and crosswind components are the regression lines, whatever the direction.
      const auto v = leeway_velocity(c, b, wind);
      const std::array<double, 2> down = {wind[0] / speed, wind[1] / speed}, right = {down[1], -down[0]};
      EXPECT_NEAR(v[0] * down[0] + v[1] * down[1], c.downwind.slope * speed + c.downwind.offset, 1e-12);
      EXPECT_NEAR(v[0] * right[0] + v[1] * right[1], c.crosswind(b).slope * speed + c.crosswind(b).offset,
                  1e-12);
      const LeewayObject object{b, 0.7, -1.3};
      for (double angle : {0.3, 1.9, -2.5, std::numbers::pi}) {
        SCOPED_TRACE(std::string(key) + " angle " + std::to_string(angle));
        const auto turned = leeway_test::rotate(wind, angle);
        const auto expected = leeway_test::rotate(v, angle);
        const auto got = leeway_velocity(c, b, turned);
        EXPECT_NEAR(got[0], expected[0], 1e-12);
        EXPECT_NEAR(got[1], expected[1], 1e-12);
        const auto mean = mean_leeway_velocity(c, b, turned),
                   mean0 = leeway_test::rotate(mean_leeway_velocity(c, b, wind), angle);
        EXPECT_NEAR(mean[0], mean0[0], 1e-12);
        EXPECT_NEAR(mean[1], mean0[1], 1e-12);
        const auto cov = leeway_velocity_covariance(c, b, turned);
        const auto cov0 = leeway_test::rotate(leeway_velocity_covariance(c, b, wind), angle);
        for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(cov[k], cov0[k], 1e-14);
        const auto mine = object.velocity(c, turned),
                   mine0 = leeway_test::rotate(object.velocity(c, wind), angle);
        EXPECT_NEAR(mine[0], mine0[0], 1e-12);
        EXPECT_NEAR(mine[1], mine0[1], 1e-12);
      }
    }
  }
}

TEST(LeewayGeometry, CalmGivesNoLeeway) {
  const LeewayClass& dead = leeway_class("PIW-6");  // offsets 10.2 cm/s downwind, ±3.9 cm/s across
  const LeewayObject object{LeewayBranch::right, 1.5, -0.5};
  for (LeewayBranch b : {LeewayBranch::right, LeewayBranch::left}) {
    EXPECT_EQ(leeway_velocity(dead, b, {0.0, 0.0}), (std::array<double, 2>{0.0, 0.0}));
    EXPECT_EQ(mean_leeway_velocity(dead, b, {0.0, 0.0}), (std::array<double, 2>{0.0, 0.0}));
    EXPECT_EQ(leeway_velocity_covariance(dead, b, {0.0, 0.0}), (std::array<double, 3>{0.0, 0.0, 0.0}));
  }
  EXPECT_EQ(object.velocity(dead, {0.0, 0.0}), (std::array<double, 2>{0.0, 0.0}));
  // Any wind at all has a direction, and the offsets apply along it (documented).
  const auto faint = leeway_velocity(dead, LeewayBranch::right, {0.0, 1e-9});
  EXPECT_NEAR(faint[0], 0.039, 1e-9);
  EXPECT_NEAR(faint[1], 0.102, 1e-9);
}

TEST(LeewayNoise, SdIsTheTabulatedOneAtTenMetresPerSecondAndLinearInTheWind) {
  const LeewayClass& raft = leeway_class("LIFE-RAFT-DB-11");  // truncation 11 sd away: no effect
  for (double speed : {1e-6, 5.0, 10.0, 20.0}) {
    const double scale = 0.5 + speed / 20.0;
    const auto cov =
        leeway_velocity_covariance(raft, LeewayBranch::right, {0.0, speed});  // wind towards north
    EXPECT_NEAR(std::sqrt(cov[2]), 0.064 * scale, 1e-12) << speed;            // downwind
    EXPECT_NEAR(std::sqrt(cov[0]), 0.036 * scale, 1e-12) << speed;            // crosswind, right
    EXPECT_NEAR(cov[1], 0.0, 1e-15);
    const auto left = leeway_velocity_covariance(raft, LeewayBranch::left, {0.0, speed});
    EXPECT_NEAR(std::sqrt(left[0]), 0.039 * scale, 1e-12) << speed;
  }
}

TEST(LeewayNoise, ErrorsArePersistentThroughAJibe) {
  const LeewayClass& boat = leeway_class("SAILBOAT-1");
  LeewayObject object{LeewayBranch::right, 0.0, 1.0};
  const auto v = object.velocity(boat, {0.0, 10.0});
  EXPECT_NEAR(v[0], 0.495 + 0.1842, 1e-12);  // one sd right of the right branch, at 10 m/s
  EXPECT_FALSE(object.step_branch(0.3, 0.3));
  EXPECT_TRUE(object.step_branch(0.3, 0.29));
  EXPECT_EQ(object.branch, LeewayBranch::left);
  EXPECT_EQ(object.crosswind_error, 1.0);
  const auto w = object.velocity(boat, {0.0, 10.0});
  EXPECT_NEAR(w[0], -0.282 + 0.2495, 1e-12);  // the same error, in the left branch's sd
  EXPECT_NEAR(w[1], 0.45, 1e-12);
}

TEST(LeewayParameters, DefaultsAreValid) {
  const LeewayParameters p;
  EXPECT_NO_THROW(p.validate());
  EXPECT_DOUBLE_EQ(p.jibing_rate * 3600.0, 0.04);
  EXPECT_EQ(p.leeway_class().key, "LIFE-RAFT-DB-10");
}

TEST(LeewayParameters, BadJibingRateIsRefused) {
  for (double rate :
       {-1e-9, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        LeewayParameters::kMaxJibingRate * 1.01, 1.0}) {
    LeewayParameters p;
    p.jibing_rate = rate;
    try {
      p.validate();
      ADD_FAILURE() << "accepted " << rate;
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.field(), "LeewayParameters.jibing_rate");
    }
  }
  LeewayParameters p;
  p.jibing_rate = 0.0;
  EXPECT_NO_THROW(p.validate());
  p.jibing_rate = LeewayParameters::kMaxJibingRate;
  EXPECT_NO_THROW(p.validate());
}

TEST(LeewayParameters, ClassValidationNamesTheField) {
  LeewayClass c = leeway_class("PIW-1");
  c.downwind.slope = -0.01;
  try {
    c.validate();
    FAIL() << "no error";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "LeewayClass.downwind.slope");
  }
  std::mt19937_64 rng(1);
  EXPECT_THROW((void)sample_leeway_object(c, LeewayBranch::right, rng), ParameterError);
  c = leeway_class("PIW-1");
  c.left.sd = std::numeric_limits<double>::quiet_NaN();
  try {
    c.validate();
    FAIL() << "no error";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "LeewayClass.left.sd");
  }
}

TEST(LeewayJibing, ProbabilityOverAnHourAtTheDefault) {
  const double rate = LeewayParameters().jibing_rate;
  EXPECT_NEAR(jibe_probability(rate, 3600.0), 1.0 - std::exp(-0.04), 1e-15);
  EXPECT_NEAR(jibe_probability(rate, 3600.0), 0.0392106, 1e-7);
  EXPECT_EQ(jibe_probability(rate, 0.0), 0.0);
  // Surviving two half hours without a jibe is surviving the hour.
  const double half = jibe_probability(rate, 1800.0);
  EXPECT_NEAR(1.0 - (1.0 - half) * (1.0 - half), jibe_probability(rate, 3600.0), 1e-15);
  EXPECT_THROW((void)jibe_probability(rate, -1.0), std::invalid_argument);
  EXPECT_THROW((void)jibe_probability(-rate, 1.0), std::invalid_argument);
  EXPECT_THROW((void)jibe_probability(rate, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

// Monte Carlo, seeded. Means within 5 standard errors sqrt(C_ii / n); covariances within 5 standard
// errors sqrt((C_ii C_jj + C_ij²) / n) of a sample covariance: a correct model fails one of these
// comparisons with a chance below 1e-5, and with the fixed seed it never does.
TEST(LeewaySampler, SampleMomentsMatchTheClosedForms) {
  struct Case {
    const char* key;
    LeewayBranch branch;
    std::array<double, 2> wind;
  };
  const std::vector<Case> cases = {{"LIFE-RAFT-DB-11", LeewayBranch::right, {12.0, 5.0}},
                                   {"SAILBOAT-1", LeewayBranch::left, {-4.0, 9.0}},
                                   {"PIW-2", LeewayBranch::right, {15.0, 0.0}},  // 12 % truncated
                                   {"PIW-1", LeewayBranch::left, {0.5, -2.0}}};
  constexpr int n = 200000;
  std::mt19937_64 rng(12);
  for (const Case& k : cases) {
    SCOPED_TRACE(k.key);
    const LeewayClass& c = leeway_class(k.key);
    const auto mean = mean_leeway_velocity(c, k.branch, k.wind);
    const auto cov = leeway_velocity_covariance(c, k.branch, k.wind);
    double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
    double lowest_slope = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      const LeewayObject o = sample_leeway_object(c, k.branch, rng);
      ASSERT_EQ(o.branch, k.branch);
      lowest_slope = std::min(lowest_slope, c.downwind.slope + c.downwind.sd * o.downwind_error / 20.0);
      const auto v = o.velocity(c, k.wind);
      sx += v[0];
      sy += v[1];
      sxx += v[0] * v[0];
      sxy += v[0] * v[1];
      syy += v[1] * v[1];
    }
    const double mx = sx / n, my = sy / n;
    const double cxx = sxx / n - mx * mx, cxy = sxy / n - mx * my, cyy = syy / n - my * my;
    EXPECT_NEAR(mx, mean[0], 5.0 * std::sqrt(cov[0] / n));
    EXPECT_NEAR(my, mean[1], 5.0 * std::sqrt(cov[2] / n));
    EXPECT_NEAR(cxx, cov[0], 5.0 * std::sqrt(2.0 * cov[0] * cov[0] / n));
    EXPECT_NEAR(cxy, cov[1], 5.0 * std::sqrt((cov[0] * cov[2] + cov[1] * cov[1]) / n));
    EXPECT_NEAR(cyy, cov[2], 5.0 * std::sqrt(2.0 * cov[2] * cov[2] / n));
    EXPECT_GE(lowest_slope, 0.0);  // no object's downwind slope is negative
    if (std::string(k.key) == "PIW-2") {
      // The truncation shows: the mean is well off the regression line, and the closed form follows.
      const auto nominal = leeway_velocity(c, k.branch, k.wind);
      EXPECT_GT(mean[0] - nominal[0], 20.0 * std::sqrt(cov[0] / n));
      EXPECT_LT(cov[0], std::pow(c.downwind.sd * (0.5 + 15.0 / 20.0), 2) * 0.9);
    }
  }
}

TEST(LeewaySampler, SeededReproducibleAndHalfOnEachBranch) {
  const LeewayClass& raft = leeway_class("LIFE-RAFT-DB-11");
  std::mt19937_64 a(77), b(77);
  constexpr int n = 100000;
  int right = 0;
  for (int i = 0; i < n; ++i) {
    const LeewayObject x = sample_leeway_object(raft, a), y = sample_leeway_object(raft, b);
    ASSERT_EQ(x.branch, y.branch);
    ASSERT_EQ(x.downwind_error, y.downwind_error);
    ASSERT_EQ(x.crosswind_error, y.crosswind_error);
    right += x.branch == LeewayBranch::right;
  }
  EXPECT_NEAR(static_cast<double>(right) / n, 0.5, 5.0 * std::sqrt(0.25 / n));
}

// 20 000 objects, all starting on the right branch, jibe at the default rate in 10-minute steps for
// 100 h: the share on the right branch follows 1/2 + 1/2 exp(−2 rate t) (two states exchanging at
// the rate) and tends to 1/2; the jibes per object and step occur at jibe_probability. Tolerances:
// 5 binomial standard errors.
TEST(LeewayJibing, BranchShareTendsToAHalfAtTheJibingRate) {
  const LeewayParameters parameters;
  const LeewayClass& raft = parameters.leeway_class();
  constexpr int n = 20000, steps = 600;
  constexpr double dt = 600.0;
  const double p = jibe_probability(parameters.jibing_rate, dt);
  std::mt19937_64 rng(4);
  std::vector<LeewayObject> objects;
  for (int i = 0; i < n; ++i) objects.push_back(sample_leeway_object(raft, LeewayBranch::right, rng));
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  long long jibes = 0;
  for (int step = 1; step <= steps; ++step) {
    for (LeewayObject& o : objects) jibes += o.step_branch(p, uniform(rng));
    if (step == 60 || step == steps) {
      int right = 0;
      for (const LeewayObject& o : objects) right += o.branch == LeewayBranch::right;
      const double share = static_cast<double>(right) / n;
      const double expected = 0.5 + 0.5 * std::exp(-2.0 * parameters.jibing_rate * step * dt);
      EXPECT_NEAR(share, expected, 5.0 * std::sqrt(expected * (1.0 - expected) / n))
          << "after " << step << " steps";
    }
  }
  const double trials = static_cast<double>(n) * steps;
  EXPECT_NEAR(static_cast<double>(jibes) / trials, p, 5.0 * std::sqrt(p * (1.0 - p) / trials));
}
