// Example 03: several aircraft searching together.
//
// The paper's stationary search (example 01) with a second radar aircraft starting on the opposite side
// of the datum: radar-1 from (−900 m, −900 m) heading east, radar-2 from (900 m, 900 m) heading west
// (examples/paper-static-team-opposite.yaml, built here in code). The team is centralised: one belief,
// updated with both aircraft's scans, and one planner that chooses both turn rates at every scan
// together (greedy's joint choice: each in turn given the other's, then coordinate ascent), keeping the
// aircraft at least 150 m apart.
//
// Every step's detection probability p_k is split between the aircraft that scanned, in proportion to
// the mass each would have detected alone (Track::detected): each aircraft's share of the team's P.
//
//   03_several_aircraft [OUTPUT_FOLDER]
//
// With OUTPUT_FOLDER, trajectory.csv (every scan: time, each aircraft's pose, turn rate and share, P_k)
// and detection.png (1 − q_k, p_k and P_k against time, as the paper's Fig. 4e–f) are written there.
// Without it nothing is written.
//
// Output: `name = value` lines (17 significant digits) for the Python twin; exit status 0 when every
// check holds, 1 otherwise.

#include <cctype>
#include <cmath>
#include <exception>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "castaway/core/grid.hpp"
#include "castaway/core/mission.hpp"
#include "castaway/core/motion.hpp"
#include "castaway/core/planner.hpp"
#include "castaway/core/prior.hpp"
#include "castaway/core/searcher.hpp"
#include "castaway/core/sensor.hpp"
#include "castaway/core/vehicle.hpp"
#include "castaway/report/output.hpp"
#include "castaway/report/report.hpp"
#include "example_checks.hpp"

namespace {

using example::check;
using example::print_value;

//! A name as a key of the `name = value` lines: letters, digits and '_' ("radar-1" gives "radar_1").
std::string key(std::string name) {
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

//! The share of P that `track` detected by `time` [s]: its shares of p_k over the scans up to then.
double share_by(const castaway::Track& track, double time, double dt) {
  const auto scans = static_cast<std::size_t>(castaway::scan_at_or_before(time, dt));
  double sum = 0.0;
  for (std::size_t k = 0; k < scans && k < track.detected.size(); ++k) sum += track.detected[k];
  return sum;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace castaway;
  try {
    // The paper's prior (160 × 160 cells of 25 m, Gaussian of σ = 500 m about the datum), target
    // stationary, radar at its defaults, aircraft at 50 m/s turning at most 1.1607 rad/s.
    const Belief prior = make_prior_belief(Grid{}, GaussianPrior{});
    auto radar = std::make_shared<const DetectionTable>(RadarSensor{});  // one table, shared by both
    const VehicleParameters uav;                                         // 50 m/s, 1.1607 rad/s

    // The team, in order: the result's Track i is searcher i's.
    std::vector<Searcher> team;
    team.push_back(make_searcher(uav, radar, Pose{-900.0, -900.0, 0.0}, "radar-1"));  // heading east
    team.push_back(make_searcher(uav, radar, Pose{900.0, 900.0, std::numbers::pi}, "radar-2"));  // west

    SearchProblem problem;
    problem.prior = prior;
    problem.motion = std::make_shared<StationaryTarget>();
    problem.searchers = team;
    problem.options.duration = 300.0;  // [s]
    problem.options.dt = 1.0;          // [s]
    problem.separation = 150.0;        // least distance between the aircraft at every scan [m]
    // problem.communication left empty: centralised, one shared belief.

    // Greedy with the joint team choice (GreedyOptions::team, TeamChoice::joint is the default).
    GreedyOptions options;
    options.team = TeamChoice::joint;
    GreedyPlanner greedy(options);
    const MissionResult result = run_mission(problem, greedy);

    // One aircraft alone, as in example 01, for comparison.
    SearchProblem alone = problem;
    alone.searchers = {team.front()};
    GreedyPlanner greedy_alone;
    const MissionResult one = run_mission(alone, greedy_alone);

    const double dt = problem.options.dt;
    const double p120 = result.cumulative_pod_at(120.0);
    const double p300 = result.cumulative_pod_at(300.0);
    print_value("P_60", result.cumulative_pod_at(60.0));
    print_value("P_120", p120);
    print_value("P_300", p300);
    print_value("one_aircraft_P_120", one.cumulative_pod_at(120.0));
    double shares_120 = 0.0, shares_300 = 0.0;
    for (const Track& track : result.tracks) {
      print_value("share_120_" + key(track.searcher), share_by(track, 120.0, dt));
      print_value("share_300_" + key(track.searcher), track.detected_total());
      shares_120 += share_by(track, 120.0, dt);
      shares_300 += track.detected_total();
    }
    print_value("least_separation_m", result.least_separation);
    print_value("MTTD_lower_bound_s", result.mttd.lower_bound);

    // --- The checks.
    // (1) The shares are a split of P: Σ over the aircraft of their shares by t is P_t (Σ_k p_k =
    //     1 − Q_K, Eq. (7)–(8)), a closed identity, to rounding (1e-12).
    check(std::abs(shares_120 - p120) <= 1e-12, "the aircraft's shares by 120 s sum to P_120 (1e-12)");
    check(std::abs(shares_300 - p300) <= 1e-12, "the aircraft's shares by 300 s sum to P_300 (1e-12)");
    // (2) Two aircraft find the target sooner than one: P_120 of the team above the single aircraft's
    //     (0.64 against 0.92, docs/results.md's team table).
    check(p120 > one.cumulative_pod_at(120.0), "the team's P_120 beats one aircraft's");
    // (3) docs/results.md, "Teams", case (b) "second on the opposite side", team greedy (joint): the
    //     filter's P_120 = 0.9233, to the 4 decimals given (5e-5).
    check(std::abs(p120 - 0.9233) <= 5e-5, "P_120 within 5e-5 of docs/results.md's 0.9233");
    // (4) The planner kept the aircraft apart (the 150 m separation, at every scan).
    check(result.least_separation >= problem.separation, "the aircraft kept at least 150 m apart");

    // --- The team's tracks and detection curves, if asked for.
    if (argc > 1) {
      OutputFolder folder(argv[1], {"trajectory.csv", "detection.png"}, /*replace=*/true);
      folder.write("trajectory.csv", trajectory_csv(result));
      folder.write("detection.png", detection_curves_figure(result, "two aircraft from opposite sides"));
      folder.commit();
      for (const char* name : {"trajectory.csv", "detection.png"})
        std::cout << "wrote " << (folder.path() / name).string() << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "03_several_aircraft: " << e.what() << "\n";
    return 1;
  }
  return example::exit_status();
}
