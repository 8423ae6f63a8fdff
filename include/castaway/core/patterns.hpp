#pragma once
//! The standard search patterns of the IAMSAR manual, and sanity baselines, as planners flown by
//! the same turn-rate-limited vehicle.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "castaway/core/planner.hpp"
#include "castaway/core/prior.hpp"

namespace castaway {

//! Sweep width of a sensor flown in a straight line at `speed`, scanning every `dt`: the integral
//! over lateral range x of the lateral range curve LRC(x) = 1 − Π_k (1 − P(D | √(x² + y_k²))), the
//! probability of detecting a target at lateral range x in one pass (scans at y_k = k · speed · dt,
//! averaged over where the target falls between scans) [m]. When more than kMaxSweepScans scans a
//! side fall within the sensor's window (a slow vehicle, a short period), Σ_k log(1 − P) is taken as
//! the integral it tends to, sampled at kMaxSweepScans points a side: the work stays bounded.
[[nodiscard]] double sweep_width(const DetectionTable& detection, double speed, double dt);
//! The lateral range curve LRC(x) that sweep_width integrates: the probability that one straight
//! pass at `speed` [m/s], scanning every `dt` [s], detects a target at lateral range `x` [m],
//! averaged over 16 phases of the scans along the track.
[[nodiscard]] double lateral_range(const DetectionTable& detection, double speed, double dt, double x);
inline constexpr int kMaxSweepScans = 1024;

enum class Pattern {
  expanding_square,  //!< IAMSAR SS: legs S, S, 2S, 2S, 3S, … from the datum, turning right
  sector,            //!< IAMSAR VS: three triangles through the datum, 120° turns, rotated 30°
  parallel_track,    //!< IAMSAR PS (creeping line): parallel tracks S apart across the area
  lawnmower,         //!< parallel tracks S apart over the prior's bounding box of 2 σ
};

[[nodiscard]] std::string to_string(Pattern pattern);

//! Where and how a pattern is laid.
struct PatternOptions {
  //! Limits of validate(). A spacing or sector leg of 1000 km is wider than any sensor sweeps over
  //! the sea; an area and datum within 10 000 km of the origin stay in the local frame the grid
  //! allows (Grid::kMaxCoordinate). A spacing resolved from the sweep width (0) may exceed
  //! kMaxTrackSpacing: it is the sensor's, not a typing error.
  static constexpr double kMaxTrackSpacing = 1e6;  //!< [m]
  static constexpr double kMaxSectorRadius = 1e6;  //!< [m]
  static constexpr double kMaxHalfExtent = 1e7;    //!< [m]
  static constexpr double kMaxDatum = 1e7;         //!< of |x| and |y| [m]
  //! Most waypoints a pattern may have (16 MB): a spacing so fine that the area takes more legs is
  //! refused (naming PatternOptions.track_spacing) instead of laid.
  static constexpr std::size_t kMaxWaypoints = 1'000'000;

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
  //! Throws ParameterError naming the field (such as PatternOptions.datum) unless every field is within
  //! its limits.
  void validate() const;
};

//! Which of a pattern's placement fields place_pattern() lays (the others are kept as given).
struct PatternPlacement {
  bool datum = true;
  bool orientation = true;
  bool half_extent = true;
};

//! A pattern laid over the search as IAMSAR lays it: the datum at the prior's mean (prior_mean);
//! the first leg / the tracks along `drift_direction` [rad, counter-clockwise from east] (east for
//! the lawnmower, and for a target without drift); the area 2 σ of the prior along and across the
//! tracks (a Gaussian's own covariance, else the covariance of the prior's mass on `grid`, at
//! least half a cell). Throws as make_prior_belief() does when the covariance needs the grid.
[[nodiscard]] PatternOptions place_pattern(PatternOptions options, const Prior& prior, const Grid& grid,
                                           std::optional<double> drift_direction,
                                           PatternPlacement which = {});

//! `options` with track_spacing 0 replaced by the sensor's sweep_width(detection, speed, dt) and
//! sector_radius 0 by 3 track spacings, checked so that a mission can refuse the pattern before it
//! starts: throws ParameterError naming PatternOptions.track_spacing when the spacing is 0 and the
//! sensor sweeps nothing (a pattern whose sensor sweeps nothing), or when the pattern would take
//! more than PatternOptions::kMaxWaypoints waypoints; otherwise as PatternOptions::validate().
[[nodiscard]] PatternOptions resolve_pattern(const PatternOptions& options, const DetectionTable& detection,
                                             double speed, double dt);

//! The pattern's waypoints in the frame of the datum at the start [m], the commence search point
//! first. The track spacing must be resolved (> 0); throws std::invalid_argument naming
//! PatternOptions.track_spacing when the pattern would take more than PatternOptions::kMaxWaypoints.
[[nodiscard]] std::vector<std::array<double, 2>> pattern_waypoints(const PatternOptions& options);

//! Throws ParameterError naming PatternOptions when a leg between `waypoints` (shifted by `offset`
//! [m]; the leg from the last back to the first included, as the pattern starts again) crosses a
//! no-fly zone that applies at `altitude` [m], naming the pattern, the leg and the zone. A pattern
//! is flown as laid, never routed around a zone: move it (datum, orientation) or shrink it.
void check_pattern_clear(Pattern pattern, const std::vector<std::array<double, 2>>& waypoints,
                         std::span<const NoFlyZone> zones, double altitude,
                         std::array<double, 2> offset = {0.0, 0.0});

//! The part of a pattern that searcher `index` of a team of `count` flies, as IAMSAR assigns
//! sub-areas to search units: a parallel-track or lawnmower area split across its tracks into
//! `count` strips of equal width, the first to the right of the tracks' direction; an expanding
//! square or a sector about the same datum, rotated by index × 90° / count (square) or
//! index × 60° / count (sector), so that the units' legs interleave. A team of one flies it whole.
[[nodiscard]] PatternOptions sub_area(const PatternOptions& options, std::size_t index, std::size_t count);

//! Flies a pattern's waypoints in order with the vehicle's turn-rate limit: the command turns the
//! heading towards the next waypoint (proportional, saturated at ±u_max); a waypoint counts as
//! reached within one turn radius, or once passed abeam. After the last waypoint the pattern starts
//! again from its first. Each searcher of a team flies its own sub_area(), its spacing from its
//! own sensor. Among no-fly zones: a pattern whose legs cross a zone that applies to its searcher
//! is refused when it is laid (check_pattern_clear, at the first plan), and each command is the
//! nearest one the searcher's NoFlyGuard admits (the turns at the ends of the legs, the way to the
//! first waypoint).
class PatternPlanner final : public Planner {
 public:
  explicit PatternPlanner(PatternOptions options);
  [[nodiscard]] Plan plan(const PlanningProblem& problem) override;
  void reset() override;
  [[nodiscard]] int replan_period() const override { return 1; }
  [[nodiscard]] std::string name() const override { return to_string(given_.pattern); }
  [[nodiscard]] std::unique_ptr<Planner> fresh() const override {
    return std::make_unique<PatternPlanner>(given_);
  }
  //! The waypoints of searcher `searcher` (empty before its first plan unless the spacing was given).
  [[nodiscard]] const std::vector<std::array<double, 2>>& waypoints(std::size_t searcher = 0) const;

 private:
  struct Leg {
    PatternOptions options;
    std::vector<std::array<double, 2>> waypoints;
    std::size_t next = 0;
    bool resolved = false;
    bool checked = false;  // against the no-fly zones (check_pattern_clear)
  };
  PatternOptions given_;                          // as constructed: reset() starts from it
  std::vector<Leg> legs_;                         // one per searcher, laid at the first plan
  std::array<double, 2> start_origin_{0.0, 0.0};  // the belief grid's origin at the first plan [m]
  bool origin_known_ = false;
};

//! A sanity baseline: a turn rate drawn uniformly from [−u_max, u_max] and held for `hold` steps
//! (each plan holds it for at most the steps the mission has left). Among no-fly zones each step
//! of the held turn is the nearest command the searcher's NoFlyGuard admits.
class RandomWalkPlanner final : public Planner {
 public:
  //! Most steps a turn rate may be held (10^9 s is 30 years at 1 s).
  static constexpr int kMaxHold = 1'000'000'000;
  //! Throws ParameterError naming RandomWalkPlanner.hold unless hold is in [1, kMaxHold].
  explicit RandomWalkPlanner(std::uint64_t seed = 1, int hold = 10);
  [[nodiscard]] Plan plan(const PlanningProblem& problem) override;
  void reset() override { rng_.seed(seed_); }
  [[nodiscard]] int replan_period() const override { return hold_; }
  [[nodiscard]] std::string name() const override { return "random_walk"; }
  [[nodiscard]] std::unique_ptr<Planner> fresh() const override {
    return std::make_unique<RandomWalkPlanner>(seed_, hold_);
  }

 private:
  std::uint64_t seed_;
  std::mt19937_64 rng_;
  int hold_;
};

}  // namespace castaway
