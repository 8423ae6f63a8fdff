// Example 01: the paper's Fig. 4, built in code without a scenario file.
//
// Bourgault, Furukawa and Durrant-Whyte (2003), Sect. 4.4: a target lost somewhere around a datum
// (a Gaussian prior of 500 m standard deviation), which does not move; one aircraft at 50 m/s with a
// downward-looking radar, starting 1.3 km south-west of the datum heading east, chooses its turn rate
// every second to minimise the probability of not detecting the target at the next scan (greedy,
// one-step lookahead), for 300 s. The example composes that search from the core library's pieces
// (grid, prior, motion model, sensor, vehicle, planner), flies it, prints the cumulative detection
// probability P_t at the report times of the paper's figure and the mean time to detection, and checks
// them (below, "The checks").
//
//   01_paper_fig4 [OUTPUT_FOLDER]
//
// With OUTPUT_FOLDER, the belief after the last scan is written there as belief_t0300s.csv (one row a
// cell: its centre and the probability that the target is in it, given no detection so far) and as
// belief_t0300s.png (the map of Fig. 4d, with the path flown). Without it nothing is written.
//
// Output: one `name = value` line per key number (17 significant digits), for the Python twin of this
// example to compare against; exit status 0 when every check holds, 1 otherwise.

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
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
#include "castaway/scenario/scenario.hpp"
#include "example_checks.hpp"

namespace {

using example::check;
using example::print_value;

}  // namespace

int main(int argc, char** argv) {
  using namespace castaway;
  try {
    // --- The search area: a grid of 160 × 160 square cells of 25 m, 4 km × 4 km centred on the datum
    // (x east, y north, in metres from the datum). Grid's defaults are the paper's; written out here.
    Grid grid;
    grid.x_min = -2000.0;   // west edge [m]
    grid.y_min = -2000.0;   // south edge [m]
    grid.cell_size = 25.0;  // [m]
    grid.nx = 160;          // columns, west to east
    grid.ny = 160;          // rows, south to north

    // --- What is known of the target before the search: the prior, a Gaussian about the datum with a
    // standard deviation of 500 m each way (covariance {xx, xy, yy} in m²). make_prior_belief integrates
    // its density over every cell; the 0.013 % of it that falls off the grid is kept as the belief's
    // outside mass, which no scan can ever detect.
    GaussianPrior prior;
    prior.mean = {0.0, 0.0};                                 // [m]
    prior.covariance = {500.0 * 500.0, 0.0, 500.0 * 500.0};  // [m²]

    // --- How it moves between scans: it does not (a stationary target; Sect. 4.4's first case).
    auto motion = std::make_shared<StationaryTarget>();

    // --- The sensor: the paper's millimetre-wave radar, Eq. (19)–(21), at its defaults (a detection
    // probability of 0.8 at the reference slant distance of 250 m, flown 250 m above the sea, an
    // attenuation of 1/250 m). The filter and the planner use it tabulated against the squared ground
    // range, neglected where it falls below 1e-5 (DetectionTable's default threshold).
    const RadarSensor radar{RadarParameters{}};
    auto detection = std::make_shared<const DetectionTable>(radar);

    // --- The aircraft: 50 m/s, turning at most 1.1607 rad/s (a 6 g turn), from (−900 m, −900 m)
    // heading east (heading 0 rad, counter-clockwise from east).
    VehicleParameters uav;
    uav.speed = 50.0;            // [m/s]
    uav.max_turn_rate = 1.1607;  // [rad/s]
    const Pose start{-900.0, -900.0, 0.0};

    // --- The search problem: the prior belief, the motion, the team (one aircraft) and the mission's
    // timing, 300 s of scans one second apart. With an output folder, the mission also keeps a copy of
    // the belief after the scan at 300 s.
    SearchProblem problem;
    problem.prior = make_prior_belief(grid, prior);
    problem.motion = motion;
    problem.searchers.push_back(make_searcher(uav, detection, start, "vehicle"));
    problem.options.duration = 300.0;  // [s]
    problem.options.dt = 1.0;          // scan period [s]
    const bool write_outputs = argc > 1;
    if (write_outputs) problem.options.snapshot_times = {300.0};

    // --- Greedy planning, Sect. 3.2: at every scan, the turn rate in [−u_max, u_max] that detects the
    // most probability mass at the next scan (9 coarse samples, then a golden-section refinement).
    GreedyPlanner greedy{GreedyOptions{}};

    // --- Fly it: plan → move → predict → scan (no detection) → record, 300 times.
    const MissionResult result = run_mission(problem, greedy);

    // P_t: the probability that the target has been detected by time t [s], had it been there to
    // detect (Eq. (7): 1 − Π q_k over the scans up to t).
    const std::vector<double> report_times{25.0, 60.0, 120.0, 180.0, 300.0};
    std::vector<double> pod;
    for (double t : report_times) {
      pod.push_back(result.cumulative_pod_at(t));
      print_value("P_" + std::to_string(static_cast<int>(t)), pod.back());
    }
    // The mean time to detection, Eq. (10), from a finite search: Σ t_k p_k over the 300 scans, and a
    // lower bound of the true MTTD (as if the 7.5 % not found by 300 s were found at the next scan).
    print_value("MTTD_within_search_s", result.mttd.within_search);
    print_value("MTTD_lower_bound_s", result.mttd.lower_bound);
    print_value("MTTD_estimate_s", result.mttd.estimate);
    print_value("prior_outside_grid", problem.prior.outside_mass() / problem.prior.total_mass());
    print_value("planning_evaluations", result.evaluations);

    // --- The checks.
    // (1) castaway's published reproduction of Fig. 4 (docs/results.md, "Stationary target, greedy,
    //     300 s"): P_300 = 0.925 to the 3 decimals given, so within 5e-4 of it.
    const double p300 = pod.back();
    check(std::abs(p300 - 0.925) <= 5e-4, "P_300 within 5e-4 of docs/results.md's 0.925");
    // (2) The paper's own value, P_300 ≈ 0.91, within the acceptance band tests/test_paper.cpp asserts
    //     (docs/results.md: 0.89–0.95; castaway's radar model and grid differ from the paper's in detail).
    check(p300 >= 0.89 && p300 <= 0.95, "P_300 in the paper's acceptance band [0.89, 0.95]");
    // (3) The same search read from the scenario file instead: the library's embedded copy of
    //     examples/paper-static-greedy.yaml (paper_scenario(), what `castaway run` flies without a file).
    //     It is the same computation, so every P_t agrees to 1e-12 (in fact to the last bit; `castaway
    //     run examples/paper-static-greedy.yaml` writes P_300 = 0.9248677208112309 into its summary.json).
    const MissionResult from_yaml = run_scenario(paper_scenario());
    double largest_difference = 0.0;
    for (double t : report_times)
      largest_difference = std::max(largest_difference,
                                    std::abs(result.cumulative_pod_at(t) - from_yaml.cumulative_pod_at(t)));
    print_value("P_300_from_scenario_file", from_yaml.cumulative_pod_at(300.0));
    print_value("largest_difference_to_scenario_file", largest_difference);
    check(largest_difference <= 1e-12, "P_t built in code equals the scenario file's to 1e-12");
    // (4) P_t never decreases and the MTTD bounds are ordered (Eq. (7), (10)).
    bool increasing = true;
    for (std::size_t k = 1; k < result.steps.size(); ++k)
      increasing = increasing && result.steps[k].cumulative_pod >= result.steps[k - 1].cumulative_pod;
    check(increasing && result.mttd.within_search <= result.mttd.lower_bound &&
              result.mttd.lower_bound <= result.mttd.estimate,
          "P_k non-decreasing, MTTD within search <= lower bound <= estimate");

    // --- The belief after the last scan, if asked for: P(target in cell | no detection in 300 scans).
    if (write_outputs) {
      const BeliefSnapshot& last = result.snapshots.back();
      const Belief& b = last.belief;
      const Grid& g = b.grid();
      const double total = b.total_mass();  // snapshots are normalised already; divided for clarity
      std::ostringstream csv;
      csv << std::setprecision(17) << "x_m,y_m,probability\n";
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i)
          csv << g.center_x(i) << ',' << g.center_y(j) << ',' << b.mass(i, j) / total << '\n';
      // An output folder as castaway writes one: staged, then moved into place by commit(); earlier
      // results of this example there are replaced (replace = true), anything else is left alone.
      const std::string csv_name = "belief_t0300s.csv";
      const std::string png_name = scan_image_name("belief", last.time, problem.options.dt);
      OutputFolder folder(argv[1], {csv_name, png_name}, /*replace=*/true);
      folder.write(csv_name, csv.str());
      folder.write(png_name, belief_figure(last, result, "paper Fig. 4d, greedy, t = 300 s"));
      folder.commit();
      std::cout << "wrote " << (folder.path() / csv_name).string() << "\n"
                << "wrote " << (folder.path() / png_name).string() << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "01_paper_fig4: " << e.what() << "\n";
    return 1;
  }
  return example::exit_status();
}
