#pragma once
// Internal to castaway::core: keeping searchers apart, for the planners and for a decentralised
// team's own check of its commands (mission.cpp).

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>

#include "castaway/core/planner.hpp"
#include "castaway/core/vehicle.hpp"

namespace castaway::detail {

//! Another searcher as seen while one chooses: where it is, the turn rate it is taken to hold,
//! its speed.
struct Other {
  Pose pose;
  double u = 0.0;
  double speed = 0.0;
};

//! How far short of `separation` the nearest of `others` comes over the next `horizon` steps when
//! `me` holds turn rate `u` and each other holds its own [m]; 0 when none does.
inline double shortfall(const Pose& me, double u, double speed, std::span<const Other> others,
                        double separation, int horizon, double dt) {
  double worst = 0.0;
  for (const Other& o : others) {
    // Too far apart to meet within the horizon: nothing to check.
    const double reach = (speed + o.speed) * dt * horizon;
    if (std::hypot(me.x - o.pose.x, me.y - o.pose.y) > separation + reach) continue;
    Pose a = me, b = o.pose;
    for (int h = 0; h < horizon; ++h) {
      a = advance(a, u, speed, dt);
      b = advance(b, o.u, o.speed, dt);
      worst = std::max(worst, separation - std::hypot(a.x - b.x, a.y - b.y));
    }
  }
  return worst;
}

//! Steps over which a command must keep the separation: a quarter turn at the slowest of
//! `turn_rates` [rad/s] and one step more (time to turn away), from 2 to 30.
inline int separation_horizon(double slowest_turn_rate, double dt) {
  return static_cast<int>(
      std::clamp(std::ceil(0.5 * std::numbers::pi / (slowest_turn_rate * dt)) + 1.0, 2.0, 30.0));
}
inline int separation_horizon(std::span<const SearcherState> team, double dt) {
  double slowest = std::numeric_limits<double>::infinity();
  for (const auto& s : team) slowest = std::min(slowest, s.vehicle.max_turn_rate);
  return separation_horizon(slowest, dt);
}

//! The command nearest `planned` (of 41 evenly spaced in [−u_max, u_max], and `planned` itself)
//! that keeps `separation` from `others` over `horizon` steps, each other holding its turn rate;
//! where none does, the one that comes least short.
inline double keep_apart(const Pose& me, double planned, double speed, double u_max,
                         std::span<const Other> others, double separation, int horizon, double dt) {
  if (shortfall(me, planned, speed, others, separation, horizon, dt) <= 0.0) return planned;
  constexpr int kCommands = 41;
  double best = planned, best_miss = std::numeric_limits<double>::infinity(), best_turn = 0.0;
  for (int k = 0; k < kCommands; ++k) {
    const double u = u_max * (-1.0 + 2.0 * k / (kCommands - 1));
    // Every command that keeps the separation counts alike: the least turn from the plan wins.
    const double miss = std::max(0.0, shortfall(me, u, speed, others, separation, horizon, dt));
    const double turn = std::abs(u - planned);
    if (miss < best_miss || (miss == best_miss && turn < best_turn)) {
      best = u;
      best_miss = miss;
      best_turn = turn;
    }
  }
  return best;
}

}  // namespace castaway::detail
