#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "castaway/core/prior.hpp"
#include "castaway/core/parameter_error.hpp"
#include "castaway/core/sensor.hpp"

using namespace castaway;

TEST(RadarSensor, PaperValuesAtKnownRanges) {
  const RadarSensor radar;
  // Eq. (21) with P_std = 0.8, d_std = h = 250 m, α = α_std = 1/250 m⁻¹.
  EXPECT_NEAR(radar.detection_probability(0.0), 0.8, 1e-15);
  // r = 250 m: d = 250√2, (1/√2)^4 = 1/4, exp(−2(√2 − 1)).
  EXPECT_NEAR(radar.detection_probability(250.0), 0.8 * 0.25 * std::exp(-2.0 * (std::sqrt(2.0) - 1.0)),
              1e-15);
  EXPECT_NEAR(radar.detection_probability(250.0), 0.0873471, 1e-7);
  // "falls to about 0.01 at r = 400 m" (NOTES.md)
  EXPECT_NEAR(radar.detection_probability(400.0), 0.0107, 5e-4);
  EXPECT_NEAR(radar.no_detection_likelihood(400.0), 1.0 - radar.detection_probability(400.0), 1e-15);
  double previous = 1.0;
  for (double r = 0.0; r < 3000.0; r += 10.0) {
    const double p = radar.detection_probability(r);
    ASSERT_LT(p, previous) << "not decreasing at r = " << r;
    ASSERT_GT(p, 0.0);
    previous = p;
  }
}

TEST(RadarSensor, ValidationRejectsALikelihoodAboveOne) {
  RadarParameters p;
  p.altitude = 100.0;  // closer than the reference distance: P(0) = 0.8 · 2.5⁴ · e^{1.2} > 1
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = RadarParameters{};
  p.p_std = 0.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  EXPECT_NO_THROW(RadarParameters{}.validate());
}

TEST(DiscSensor, FlatInsideSmoothEdgeZeroOutside) {
  const DiscSensor disc(DiscParameters{0.9, 200.0, 100.0});
  EXPECT_DOUBLE_EQ(disc.detection_probability(0.0), 0.9);
  EXPECT_DOUBLE_EQ(disc.detection_probability(200.0), 0.9);
  EXPECT_NEAR(disc.detection_probability(250.0), 0.45, 1e-12);
  EXPECT_DOUBLE_EQ(disc.detection_probability(300.0), 0.0);
  // Continuous, with a continuous derivative at both ends of the edge.
  const double e = 1e-6;
  EXPECT_NEAR(disc.detection_probability(200.0 + e), 0.9, 1e-9);
  EXPECT_NEAR(disc.detection_probability(300.0 - e), 0.0, 1e-9);
  EXPECT_NEAR((disc.detection_probability(300.0 - e) - disc.detection_probability(300.0 - 2 * e)) / e, 0.0,
              1e-5);
  EXPECT_NEAR(disc.range_below(0.45), 250.0, 1e-9);
}

TEST(DetectionTable, MatchesTheModelInsideItsWindow) {
  const RadarSensor radar;
  const DetectionTable table(radar);
  EXPECT_NEAR(radar.detection_probability(table.window_radius()), DetectionTable::kDefaultThreshold, 1e-8);
  EXPECT_LT(table.neglected_fraction(), 1e-3);
  EXPECT_GT(table.sweep_area(), 0.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> r(0.0, table.window_radius());
  for (int k = 0; k < 2000; ++k) {
    const double range = r(rng);
    ASSERT_NEAR(table.detection_probability_sq(range * range), radar.detection_probability(range), 2e-5)
        << "at r = " << range;
  }
  EXPECT_DOUBLE_EQ(table.detection_probability_sq(std::pow(table.window_radius() + 1.0, 2)), 0.0);
}

TEST(DetectionTable, SweepAreaOfTheDiscIsItsClosedForm) {
  // ∫ P dA for the raised-cosine disc: p (π R² + ∫_R^{R+w} (1 + cos(π(r−R)/w)) π r dr).
  const DiscParameters p{0.5, 150.0, 60.0};
  const DetectionTable table(DiscSensor{p}, 1e-12);
  const double R = p.radius, w = p.edge_width;
  const double edge = std::numbers::pi * ((R + w) * (R + w) - R * R) / 2.0 - 2.0 * w * w / std::numbers::pi;
  EXPECT_NEAR(table.sweep_area(), p.p_max * (std::numbers::pi * R * R + edge), 1e-3);
}

TEST(DetectionTable, WindowedSumsEqualTheBruteForceSum) {
  const Grid g = Grid::centered(0.0, 0.0, 4000.0, 4000.0, 25.0);
  Belief b = make_prior_belief(g, GaussianPrior{});
  const RadarSensor radar;
  const DetectionTable table(radar);
  const double sx = 137.0, sy = -221.0;
  double brute = 0.0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      brute += b.mass(i, j) * radar.detection_probability(std::hypot(g.center_x(i) - sx, g.center_y(j) - sy));
  const double windowed = table.detected_mass(g, b.cell_mass(), sx, sy);
  EXPECT_NEAR(windowed, brute, 1e-5 * brute);
  // The update removes exactly the mass it reports and leaves no negative mass.
  const double before = b.grid_mass();
  const double removed = table.apply_no_detection(g, b.cell_mass(), sx, sy);
  EXPECT_NEAR(removed, windowed, 1e-15);
  EXPECT_NEAR(b.grid_mass(), before - removed, 1e-12);
  for (double m : b.cell_mass()) ASSERT_GE(m, 0.0);
}

TEST(DetectionTable, WindowAtTheGridEdgeIsClipped) {
  const Grid g = Grid::centered(0.0, 0.0, 1000.0, 1000.0, 25.0);
  Belief b(g, std::vector<double>(g.cell_count(), 1.0 / static_cast<double>(g.cell_count())), 0.0);
  const DetectionTable table(RadarSensor{});
  const double corner = table.detected_mass(g, b.cell_mass(), g.x_min, g.y_min);
  const double centre = table.detected_mass(g, b.cell_mass(), 0.0, 0.0);
  EXPECT_GT(corner, 0.0);
  EXPECT_LT(corner, centre);
  EXPECT_DOUBLE_EQ(table.detected_mass(g, b.cell_mass(), 1e5, 1e5), 0.0);
}

TEST(DetectionTable, TruncatedTableKeepsTheValuesAndShrinksTheWindow) {
  const DetectionTable full(RadarSensor{});
  const DetectionTable planning = full.truncated(1e-3);
  EXPECT_LT(planning.window_radius(), full.window_radius());
  EXPECT_NEAR(RadarSensor{}.detection_probability(planning.window_radius()), 1e-3, 2e-5);
  EXPECT_GT(planning.neglected_fraction(), full.neglected_fraction());
  EXPECT_LT(planning.neglected_fraction(), 0.01);
  for (double r = 0.0; r < planning.window_radius(); r += 7.0)
    ASSERT_DOUBLE_EQ(planning.detection_probability_sq(r * r), full.detection_probability_sq(r * r));
}

// Issue 9: numbers at their extremes.

//! A sensor model of somebody's own, without limits: P(D) = 0.9 out to 6e10 m.
class HugeDisc final : public SensorModel {
 public:
  [[nodiscard]] double detection_probability(double r) const override { return r < 6e10 ? 0.9 : 0.0; }
  [[nodiscard]] double range_below(double) const override { return 6e10; }
  [[nodiscard]] std::string name() const override { return "huge disc"; }
  [[nodiscard]] std::unique_ptr<SensorModel> clone() const override { return std::make_unique<HugeDisc>(); }
};

//! A sensor model of somebody's own that gives what no probability can be.
class Broken final : public SensorModel {
 public:
  Broken(double p, double range) : p_(p), range_(range) {}
  [[nodiscard]] double detection_probability(double r) const override { return r < 50.0 ? p_ : 0.0; }
  [[nodiscard]] double range_below(double) const override { return range_; }
  [[nodiscard]] std::string name() const override { return "broken"; }
  [[nodiscard]] std::unique_ptr<SensorModel> clone() const override { return std::make_unique<Broken>(*this); }

 private:
  double p_, range_;
};

TEST(DetectionTable, RefusesASensorThatGivesNoProbabilityOrNoRange) {
  for (const double p : {std::nan(""), 1.5, -0.1, std::numeric_limits<double>::infinity()}) {
    try {
      const DetectionTable t{Broken{p, 100.0}};
      FAIL() << "P(D) = " << p << " was tabulated";
    } catch (const ParameterError& e) {
      EXPECT_NE(std::string(e.what()).find("DetectionTable.sensor: the broken sensor gives P(D | r) = "),
                std::string::npos)
          << e.what();
    }
  }
  for (const double range : {std::nan(""), -1.0, std::numeric_limits<double>::infinity()})
    EXPECT_THROW(DetectionTable(Broken{0.5, range}), ParameterError) << range;
  EXPECT_NO_THROW(DetectionTable(Broken{1.0, 100.0}));  // certain detection is a probability
}

TEST(DetectionTable, AWindowWiderThanTheGridCoversAllOfIt) {
  // A disc of 6e10 m sees every cell: its window's rows and columns used to overflow an int and
  // select none, a probability of detection of 0 (a wrong answer, not a crash). castaway's disc is
  // limited to 1e6 m, but a sensor model is an extension point: the table guards itself.
  const Grid g = Grid::centered(0.0, 0.0, 1000.0, 1000.0, 25.0);
  const Belief b(g, std::vector<double>(g.cell_count(), 1.0 / static_cast<double>(g.cell_count())), 0.0);
  const DetectionTable huge{HugeDisc{}};
  EXPECT_NEAR(huge.detected_mass(g, b.cell_mass(), 0.0, 0.0), 0.9, 1e-12);
  EXPECT_NEAR(huge.detected_mass(g, b.cell_mass(), 1e10, -3e10), 0.9, 1e-12);
  // A sensor far away, or at no position at all, sees nothing.
  const DetectionTable radar(RadarSensor{});
  EXPECT_EQ(radar.detected_mass(g, b.cell_mass(), 1e300, -1e300), 0.0);
  EXPECT_EQ(radar.detected_mass(g, b.cell_mass(), std::nan(""), 0.0), 0.0);
  EXPECT_EQ(huge.detected_mass(g, b.cell_mass(), 0.0, std::nan("")), 0.0);
  // The limits keep such a disc out of a scenario, and out of a DiscSensor built in code.
  try {
    DiscParameters{0.9, 6e10, 100.0}.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "DiscParameters.radius: must be in [0, 1e+06] m (got 6e+10)");
  }
  EXPECT_THROW(DiscSensor(DiscParameters{0.9, 6e10, 100.0}), std::invalid_argument);
  EXPECT_THROW(RadarSensor(RadarParameters{1.5}), std::invalid_argument);
}

TEST(DetectionTable, ExtremeSensorsGiveATableOrAClearError) {
  // A radar whose reference distance is tiny detects nothing: a valid, empty table.
  RadarParameters blind;
  blind.d_std = 1e-300;
  EXPECT_NO_THROW(blind.validate());
  const DetectionTable nothing((RadarSensor(blind)));
  EXPECT_EQ(nothing.detection_probability_sq(0.0), 0.0);
  EXPECT_EQ(nothing.sweep_area(), 0.0);
  // A likelihood that never falls below the threshold: a bounded search, then an error naming it.
  struct Everywhere final : SensorModel {
    [[nodiscard]] double detection_probability(double) const override { return 0.5; }
    [[nodiscard]] std::string name() const override { return "everywhere"; }
    [[nodiscard]] std::unique_ptr<SensorModel> clone() const override {
      return std::make_unique<Everywhere>();
    }
  };
  try {
    const DetectionTable t{Everywhere{}};
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("DetectionTable.threshold:", 0), 0u) << e.what();
  }
  // More nodes than the table allows are refused before they are allocated.
  EXPECT_THROW(
      DetectionTable(RadarSensor{}, DetectionTable::kDefaultThreshold, std::numeric_limits<int>::max()),
      std::invalid_argument);
}

TEST(SensorParameters, ValidateKeepsEachValueInItsPhysicalRange) {
  auto key = [](const auto& p) {
    try {
      p.validate();
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      return what.substr(0, what.find(':'));
    }
    return std::string();
  };
  RadarParameters r;
  EXPECT_EQ(key(r), "");
  r.p_std = 1.5;
  EXPECT_EQ(key(r), "RadarParameters.p_std");
  r = RadarParameters{};
  r.altitude = 1e6;
  EXPECT_EQ(key(r), "RadarParameters.altitude");
  r = RadarParameters{};
  r.d_std = -0.0;
  EXPECT_EQ(key(r), "RadarParameters.d_std");
  r = RadarParameters{};
  r.alpha = 2.0;
  EXPECT_EQ(key(r), "RadarParameters.alpha");
  r = RadarParameters{};
  r.alpha_std = std::numeric_limits<double>::infinity();
  EXPECT_EQ(key(r), "RadarParameters.alpha_std");
  DiscParameters d;
  EXPECT_EQ(key(d), "");
  d.edge_width = 0.0;
  EXPECT_EQ(key(d), "DiscParameters.edge_width");
  d = DiscParameters{};
  d.p_max = std::numeric_limits<double>::denorm_min();
  EXPECT_EQ(key(d), "");  // tiny, but a probability
  d.p_max = 1.0 + 1e-15;
  EXPECT_EQ(key(d), "DiscParameters.p_max");
}
