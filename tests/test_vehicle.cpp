#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "castaway/core/vehicle.hpp"

using namespace castaway;

TEST(Vehicle, ConstantTurnRateFliesTheClosedFormCircle) {
  // Eq. (13)–(15) are exact on a circle of radius V/u about the turn centre.
  const double V = 50.0, u = 0.3, dt = 1.0;
  const Pose start{-900.0, -900.0, 0.4};
  const double R = V / u;
  const double cx = start.x - R * std::sin(start.heading), cy = start.y + R * std::cos(start.heading);
  Pose p = start;
  for (int k = 1; k <= 200; ++k) {
    p = advance(p, u, V, dt);
    const double th = start.heading + u * k * dt;
    ASSERT_NEAR(p.x, cx + R * std::sin(th), 1e-8) << "step " << k;
    ASSERT_NEAR(p.y, cy - R * std::cos(th), 1e-8) << "step " << k;
    ASSERT_NEAR(std::remainder(p.heading - th, 2.0 * std::numbers::pi), 0.0, 1e-9);
  }
}

TEST(Vehicle, RightTurnsAreClockwise) {
  const Pose p = advance(Pose{0.0, 0.0, 0.0}, -0.5, 50.0, 1.0);
  EXPECT_LT(p.y, 0.0);
  EXPECT_NEAR(p.heading, -0.5, 1e-15);
}

TEST(Vehicle, ExactAndContinuousAsTheTurnRateVanishes) {
  const Pose start{10.0, 20.0, 1.0};
  const Pose straight = advance(start, 0.0, 50.0, 1.0);
  EXPECT_NEAR(straight.x, 10.0 + 50.0 * std::cos(1.0), 1e-12);  // Eq. (16)
  EXPECT_NEAR(straight.y, 20.0 + 50.0 * std::sin(1.0), 1e-12);  // Eq. (17)
  // Either side of the series/direct switch of sin(a)/a the chord is continuous to rounding.
  for (double u : {1e-12, 1e-8, 1.9e-4, 2.1e-4, 1e-3}) {
    const Pose p = advance(start, u, 50.0, 1.0);
    const double chord = 2.0 * 50.0 / u * std::sin(u / 2.0);
    const double x = start.x + chord * std::cos(start.heading + u / 2.0);
    ASSERT_NEAR(p.x, x, 1e-9) << "u = " << u;
  }
  EXPECT_NEAR(sinc(1e-5), std::sin(1e-5) / 1e-5, 3e-16);
  EXPECT_NEAR(sinc(2e-4), std::sin(2e-4) / 2e-4, 3e-16);
}

TEST(Vehicle, StepLengthIsTheChordOfTheArc) {
  const double V = 50.0, u = 1.1607;
  const Pose p = advance(Pose{}, u, V, 1.0);
  EXPECT_NEAR(std::hypot(p.x, p.y), 2.0 * V / u * std::sin(u / 2.0), 1e-12);
  EXPECT_LT(std::hypot(p.x, p.y), V);
}

TEST(Vehicle, PaperTurnRateIsASixGTurn) {
  // g √(n² − 1) / V with n = 6, V = 50 m/s.
  EXPECT_NEAR(9.80665 * std::sqrt(35.0) / 50.0, VehicleParameters{}.max_turn_rate, 2e-3);
}

TEST(Vehicle, ValidateNamesTheField) {
  VehicleParameters v;
  v.max_turn_rate = 0.0;
  try {
    v.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("VehicleParameters.max_turn_rate"), std::string::npos);
  }
  v = VehicleParameters{};
  v.speed = 60.0;
  v.max_speed = 55.0;
  EXPECT_THROW(v.validate(), std::invalid_argument);
  v.max_speed.reset();
  v.min_speed = 65.0;
  EXPECT_THROW(v.validate(), std::invalid_argument);
  v.min_speed = 40.0;
  v.max_speed = 80.0;
  EXPECT_NO_THROW(v.validate());
  EXPECT_NO_THROW(VehicleParameters{}.validate());
}

// Issue 9: physical limits, so a typing error in a scenario cannot fly a vehicle nothing can fly.
TEST(Vehicle, ValidateKeepsEachValueInItsPhysicalRange) {
  auto message = [](const VehicleParameters& v) {
    try {
      v.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  VehicleParameters v;
  v.max_turn_rate = 1e15;  // hung the greedy planner's refinement
  EXPECT_EQ(message(v), "VehicleParameters.max_turn_rate: must be in (0, 6.28319] rad/s (got 1e+15)");
  v.max_turn_rate = VehicleParameters::kMaxTurnRate;
  EXPECT_EQ(message(v), "");
  v = VehicleParameters{};
  v.speed = 1001.0;
  EXPECT_EQ(message(v).rfind("VehicleParameters.speed: must be in (0, 1000] m/s", 0), 0u) << message(v);
  v.speed = std::numeric_limits<double>::denorm_min();
  EXPECT_EQ(message(v), "");
  v.speed = -0.0;
  EXPECT_EQ(message(v).rfind("VehicleParameters.speed:", 0), 0u) << message(v);
  v = VehicleParameters{};
  v.min_speed = 1e9;
  EXPECT_EQ(message(v).rfind("VehicleParameters.min_speed:", 0), 0u) << message(v);
  v = VehicleParameters{};
  v.max_speed = std::numeric_limits<double>::infinity();
  EXPECT_EQ(message(v).rfind("VehicleParameters.max_speed: must be a finite number", 0), 0u) << message(v);
}
