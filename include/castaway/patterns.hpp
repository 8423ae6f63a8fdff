#pragma once
//! The standard search patterns of the IAMSAR manual, and sanity baselines, as planners flown by
//! the same turn-rate-limited vehicle.

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "castaway/planner.hpp"

namespace castaway {

//! Sweep width of a sensor flown in a straight line at `speed`, scanning every `dt`: the integral
//! over lateral range x of the lateral range curve LRC(x) = 1 − Π_k (1 − P(D | √(x² + y_k²))), the
//! probability of detecting a target at lateral range x in one pass (scans at y_k = k · speed · dt,
//! averaged over where the target falls between scans) [m].
[[nodiscard]] double sweep_width(const DetectionTable& detection, double speed, double dt);

enum class Pattern {
  expanding_square,  //!< IAMSAR SS: legs S, S, 2S, 2S, 3S, … from the datum, turning right
  sector,            //!< IAMSAR VS: three triangles through the datum, 120° turns, rotated 30°
  parallel_track,    //!< IAMSAR PS (creeping line): parallel tracks S apart across the area
  lawnmower,         //!< parallel tracks S apart over the prior's bounding box of 2 σ
};

[[nodiscard]] std::string to_string(Pattern pattern);

//! Where and how a pattern is laid.
struct PatternOptions {
  Pattern pattern = Pattern::expanding_square;
  std::array<double, 2> datum{0.0, 0.0};  //!< the prior's mean at the start [m]
  //! Direction of the first leg / of the tracks, counter-clockwise from east [rad]: the drift
  //! direction for a drifting target (IAMSAR: legs along the drift), else east.
  double orientation = 0.0;
  double track_spacing = 0.0;  //!< S [m]; 0 = the sweep width (coverage factor 1)
  double sector_radius = 0.0;  //!< VS leg length [m]; 0 = 3 S
  std::array<double, 2> half_extent{
      1000.0, 1000.0};  //!< PS / lawnmower area: half-length along and across the tracks [m]
  //! Waypoints move with the belief's frame (the mean drift), so the pattern is flown relative to
  //! the drifting datum.
  bool follow_drift = true;
  void validate() const;
};

//! The pattern's waypoints in the frame of the datum at the start [m], the commence search point
//! first.
[[nodiscard]] std::vector<std::array<double, 2>> pattern_waypoints(const PatternOptions& options);

//! Flies a pattern's waypoints in order with the vehicle's turn-rate limit: the command turns the
//! heading towards the next waypoint (proportional, saturated at ±u_max); a waypoint counts as
//! reached within one turn radius, or once passed abeam. After the last waypoint the pattern starts
//! again from its first.
class PatternPlanner final : public Planner {
 public:
  explicit PatternPlanner(PatternOptions options);
  [[nodiscard]] Plan plan(const PlanningProblem& problem) override;
  [[nodiscard]] int replan_period() const override { return 1; }
  [[nodiscard]] std::string name() const override { return to_string(options_.pattern); }
  [[nodiscard]] const std::vector<std::array<double, 2>>& waypoints() const { return waypoints_; }

 private:
  PatternOptions options_;
  std::vector<std::array<double, 2>> waypoints_;
  std::size_t next_ = 0;
  double elapsed_ = 0.0;
  bool spacing_resolved_ = false;
};

//! A sanity baseline: a turn rate drawn uniformly from [−u_max, u_max] and held for `hold` steps.
class RandomWalkPlanner final : public Planner {
 public:
  explicit RandomWalkPlanner(std::uint64_t seed = 1, int hold = 10);
  [[nodiscard]] Plan plan(const PlanningProblem& problem) override;
  [[nodiscard]] int replan_period() const override { return hold_; }
  [[nodiscard]] std::string name() const override { return "random_walk"; }

 private:
  std::mt19937_64 rng_;
  int hold_;
};

}  // namespace castaway
