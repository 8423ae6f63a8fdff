// Example 02: a sensor model of your own, flown on the paper's search.
//
// castaway's filter, planners and Monte Carlo trials need only one thing of a sensor: P(D | r), the
// probability that one scan detects a target at ground range r [m] (a sensor whose likelihood depends
// only on the range, Eq. (4)). Any class derived from castaway::SensorModel gives it; DetectionTable
// tabulates it for the filter. Here, an infrared camera looking down (a "FLIR"): it sees a warm raft
// well near nadir and hardly at all beyond the edge of its field of view, a logistic fall
//     P(D | r) = p_max / (1 + exp((r − r50) / w)),
// with p_max = 0.9 (the detection probability near nadir: 0.894 at r = 0), r50 = 150 m (the range
// where it has fallen to half of p_max) and w = 30 m (how sharp the edge is: from 0.73 p_max to
// 0.27 p_max over r50 ± w). It sweeps about as much area per scan as the paper's radar, but with a
// flat top and a sharp edge instead of the radar's peaked fall.
//
// The example tabulates it, checks the table against the model and against its closed-form sweep
// area, flies it greedily on the paper's stationary search (example 01's problem) beside the radar,
// and checks the filter's P_300 for it against Monte Carlo trials of the truth.
//
//   02_custom_sensor [OUTPUT_FOLDER]
//
// With OUTPUT_FOLDER, sensors.csv (P(D | r) of both sensors, as modelled and as tabulated, every 5 m)
// and pod_comparison.png (P_t of the two searches) are written there. Without it nothing is written.
//
// Output: `name = value` lines (17 significant digits) for the Python twin; exit status 0 when every
// check holds, 1 otherwise.

#include <algorithm>
#include <cmath>
#include <exception>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "castaway/core/evaluation.hpp"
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

//! The infrared camera's parameters.
struct LogisticParameters {
  double p_max = 0.9;   //!< detection probability at nadir (r = 0, for r50 >> w)
  double r50 = 150.0;   //!< ground range where P(D | r) = p_max / 2 [m]
  double width = 30.0;  //!< w, the sharpness of the edge [m]
};

//! The sensor model: a class derived from castaway::SensorModel gives P(D | r), a name for outputs,
//! and a copy of itself. SensorModel::range_below (where P(D | r) falls below a threshold, the
//! table's window) finds it by bisection on the decreasing tail; override it when it is known in
//! closed form, as here.
class LogisticSensor final : public castaway::SensorModel {
 public:
  explicit LogisticSensor(LogisticParameters p) : p_(p) {}
  [[nodiscard]] double detection_probability(double ground_range) const override {
    // exp overflows to +inf far beyond the edge, where P(D | r) = 0 as it should be.
    return p_.p_max / (1.0 + std::exp((ground_range - p_.r50) / p_.width));
  }
  //! P(D | r) = threshold at r = r50 + w ln(p_max / threshold − 1).
  [[nodiscard]] double range_below(double threshold) const override {
    if (threshold >= p_.p_max) return 0.0;
    return std::max(0.0, p_.r50 + p_.width * std::log(p_.p_max / threshold - 1.0));
  }
  [[nodiscard]] std::string name() const override { return "logistic"; }
  [[nodiscard]] std::unique_ptr<castaway::SensorModel> clone() const override {
    return std::make_unique<LogisticSensor>(*this);
  }
  [[nodiscard]] const LogisticParameters& parameters() const { return p_; }

 private:
  LogisticParameters p_;
};

//! The sweep area ∫ P(D | r) 2πr dr over the whole plane [m²], in closed form: with x = r50 / w,
//!   ∫_0^∞ p_max / (1 + e^{(r − r50)/w}) 2πr dr = 2π p_max w² (−Li₂(−e^x))
//!     = π p_max (r50² + π² w² / 3) + 2π p_max w² Li₂(−e^{−x}),
//! (a Fermi–Dirac integral), the last term's series Σ_k (−1)^k e^{−kx} / k² converging fast for x > 0.
double logistic_sweep_area(const LogisticParameters& p) {
  const double x = p.r50 / p.width;
  double li2 = 0.0;  // Li₂(−e^{−x})
  for (int k = 1; k <= 200; ++k) li2 += (k % 2 ? -1.0 : 1.0) * std::exp(-k * x) / (double(k) * k);
  const double pi = std::numbers::pi;
  return pi * p.p_max * (p.r50 * p.r50 + pi * pi * p.width * p.width / 3.0) +
         2.0 * pi * p.p_max * p.width * p.width * li2;
}

//! The paper's stationary search (example 01) with the aircraft carrying `detection`.
castaway::SearchProblem paper_problem(std::shared_ptr<const castaway::DetectionTable> detection) {
  using namespace castaway;
  SearchProblem problem;
  problem.prior = make_prior_belief(Grid{}, GaussianPrior{});  // 160 × 160 cells of 25 m, σ = 500 m
  problem.motion = std::make_shared<StationaryTarget>();
  problem.searchers.push_back(
      make_searcher(VehicleParameters{}, std::move(detection), Pose{-900.0, -900.0, 0.0}, "vehicle"));
  problem.options.duration = 300.0;  // [s]
  problem.options.dt = 1.0;          // [s]
  return problem;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace castaway;
  try {
    const LogisticParameters flir_parameters;
    const LogisticSensor flir(flir_parameters);

    // --- The table the filter uses: P(D | r) at 4096 nodes evenly spaced in r², out to the range where
    // it falls below 1e-5 (the window); every scan then touches only the cells inside the window.
    const auto table = std::make_shared<const DetectionTable>(flir, DetectionTable::kDefaultThreshold);
    print_value("window_radius_m", table->window_radius());
    print_value("sweep_area_m2", table->sweep_area());
    print_value("neglected_fraction", table->neglected_fraction());
    const double closed_form = logistic_sweep_area(flir_parameters);
    print_value("sweep_area_closed_form_m2", closed_form);

    // (1) The table's sweep area (its Simpson integral over the window) against the closed form over
    //     the whole plane: they differ by the tail beyond the window (neglected_fraction, about 1e-5
    //     here) and the quadrature error, so to 1e-3 relative, tighter than the 1 % a sweep-width
    //     estimate needs.
    check(std::abs(table->sweep_area() - closed_form) <= 1e-3 * closed_form,
          "the table's sweep area equals the closed form to 1e-3");
    // (2) The tabulated likelihood against the model at ranges across the edge: linear interpolation
    //     in r² between nodes about 0.2 m apart in r at r50 is exact to well below 1e-4.
    double largest_table_error = 0.0;
    for (double r = 0.0; r < table->window_radius(); r += 7.5)
      largest_table_error = std::max(largest_table_error, std::abs(table->detection_probability_sq(r * r) -
                                                                   flir.detection_probability(r)));
    print_value("largest_table_error", largest_table_error);
    check(largest_table_error <= 1e-4, "the table reproduces P(D | r) to 1e-4 inside its window");

    // --- Fly it: the paper's stationary search, greedy, 300 s; and beside it the paper's radar, whose
    // sweep area is about the same (70 000 against 72 000 m²).
    SearchProblem flir_problem = paper_problem(table);
    GreedyPlanner greedy;
    const MissionResult flir_result = run_mission(flir_problem, greedy);
    const auto radar_table = std::make_shared<const DetectionTable>(RadarSensor{});
    print_value("radar_sweep_area_m2", radar_table->sweep_area());
    const MissionResult radar_result = run_mission(paper_problem(radar_table), greedy);

    for (double t : {25.0, 60.0, 120.0, 180.0, 300.0})
      print_value("P_" + std::to_string(static_cast<int>(t)), flir_result.cumulative_pod_at(t));
    print_value("MTTD_lower_bound_s", flir_result.mttd.lower_bound);
    print_value("radar_P_120", radar_result.cumulative_pod_at(120.0));
    print_value("radar_P_300", radar_result.cumulative_pod_at(300.0));

    // Sweep area alone does not set P: the logistic camera sweeps 3 % more area per scan than the radar
    // yet finds less by 300 s (0.907 against 0.925 when this was written), having flown another path.
    // How a sensor's likelihood falls with range shapes the paths greedy chooses and how much their
    // scans overlap; the example shows the effect, not a law (another w or r50 may turn it round).
    // (3) The custom sensor was flown: its path and P_300 are not the radar's.
    const double flir_p300 = flir_result.cumulative_pod_at(300.0);
    const double radar_p300 = radar_result.cumulative_pod_at(300.0);
    check(std::abs(flir_p300 - radar_p300) > 1e-6, "the logistic sensor's P_300 differs from the radar's");

    // (4) Is the filter telling the truth about this sensor? 4000 Monte Carlo trials: each draws a true
    //     target from the prior (a point anywhere in its cell), flies the path above, and draws every
    //     scan's detection from the sensor at the target's true distance. The share detected by 300 s
    //     must lie within 4 binomial standard errors of the filter's P_300: for a filter that is right,
    //     this check fails by chance with probability 6e-5 (|z| > 4, two-sided); a seed fixes the draws.
    TrialOptions trials;
    trials.trials = 4000;
    trials.seed = 1;
    const Evaluation e = evaluate_mission(flir_problem, flir_result, trials);
    const std::size_t k = e.scan_at(300.0);
    const double standard_error = std::sqrt(e.predicted[k] * (1.0 - e.predicted[k]) / e.trials);
    print_value("P_300_predicted", e.predicted[k]);
    print_value("P_300_empirical", e.empirical[k]);
    print_value("P_300_band_lower", e.lower[k]);
    print_value("P_300_band_upper", e.upper[k]);
    print_value("P_300_z", (e.empirical[k] - e.predicted[k]) / standard_error);
    check(std::abs(e.empirical[k] - e.predicted[k]) <= 4.0 * standard_error,
          "Monte Carlo P_300 within 4 standard errors of the filter's");

    // --- The two sensors and the two searches, if asked for.
    if (argc > 1) {
      const RadarSensor radar;
      std::ostringstream csv;
      csv << std::setprecision(17) << "range_m,logistic_model,logistic_table,radar_model,radar_table\n";
      for (double r = 0.0; r <= 600.0; r += 5.0)
        csv << r << ',' << flir.detection_probability(r) << ',' << table->detection_probability_sq(r * r)
            << ',' << radar.detection_probability(r) << ',' << radar_table->detection_probability_sq(r * r)
            << '\n';
      OutputFolder folder(argv[1], {"sensors.csv", "pod_comparison.png"}, /*replace=*/true);
      folder.write("sensors.csv", csv.str());
      const std::vector<std::pair<std::string, const MissionResult*>> runs{
          {"logistic (infrared)", &flir_result}, {"radar", &radar_result}};
      folder.write("pod_comparison.png",
                   pod_comparison_figure(runs, "paper's static search, greedy, two sensors"));
      folder.commit();
      for (const char* name : {"sensors.csv", "pod_comparison.png"})
        std::cout << "wrote " << (folder.path() / name).string() << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "02_custom_sensor: " << e.what() << "\n";
    return 1;
  }
  return example::exit_status();
}
