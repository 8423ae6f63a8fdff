// Example 04: evaluate a search against the truth, and compare planners.
//
// The filter's P_t is a prediction: the probability that the target would have been detected by time
// t, if the prior, the motion model and the sensor model are right and the cells fine enough. A Monte
// Carlo evaluation checks it: every trial draws a true target from the prior (a point anywhere in its
// cell), flies the mission's path over it, and draws each scan's detection from the sensor at the
// target's true distance; the share of trials detected by t, with its Wilson band, should match P_t.
//
// Part A evaluates the paper's search (the embedded scenario, castaway::paper_scenario(): example 01's
// problem, greedy, 300 s) by hand, as `castaway evaluate` does: prepare → run_mission →
// evaluate_mission → write_evaluation_outputs. Part B compares three planners on it, as `castaway
// compare` does: greedy (one-step lookahead), receding horizon (3 turn rates of 10 s, replanned every
// 10 s) and the lawnmower pattern (parallel tracks one sweep width apart over ±2σ of the prior), each
// flown once and evaluated with 2000 trials (seed 1); the table is printed and written, with the
// figure of the three P_t curves ("plotting the table").
//
//   04_evaluate_and_compare [OUTPUT_FOLDER]
//
// OUTPUT_FOLDER (default: out/04_evaluate_and_compare in the build tree) receives compare.md,
// compare.csv, paper-static-greedy.png (P_t of the three planners) and evaluation/ (evaluation.json and
// evaluation.png of part A). Earlier results of this example there are replaced.
//
// Output: `name = value` lines (17 significant digits) for the Python twin, then the Markdown table;
// exit status 0 when every check holds, 1 otherwise.

#include <cmath>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "castaway/core/evaluation.hpp"
#include "castaway/core/mission.hpp"
#include "castaway/report/output.hpp"
#include "castaway/report/report.hpp"
#include "castaway/scenario/compare.hpp"
#include "castaway/scenario/scenario.hpp"
#include "example_checks.hpp"

#ifndef CASTAWAY_EXAMPLE_OUT
#define CASTAWAY_EXAMPLE_OUT "out/04_evaluate_and_compare"
#endif

namespace {

using example::check;
using example::print_value;

//! The binomial standard error of `trials` trials of probability p.
double standard_error(double p, int trials) { return std::sqrt(p * (1.0 - p) / trials); }

}  // namespace

int main(int argc, char** argv) {
  using namespace castaway;
  try {
    const std::filesystem::path out = argc > 1 ? argv[1] : CASTAWAY_EXAMPLE_OUT;
    const Scenario scenario = paper_scenario();
    const double end = scenario.report_times.back();  // the last report time, 300 s
    const std::string end_label = time_label(end);

    // The trials: 2000, seeded. Trial i draws from its own generator seeded by (seed, i), so the result
    // does not depend on the number of threads (0: every core).
    TrialOptions trials;
    trials.trials = 2000;
    trials.seed = 1;
    trials.confidence = 0.95;  // of the Wilson band

    // The output folder, opened (and locked) before anything is flown, for the files of both parts.
    const std::string figure = output_name(scenario.name) + ".png";
    OutputFolder folder(out, {"compare.md", "compare.csv", figure, "evaluation"}, /*replace=*/true);

    // --- Part A: one search evaluated by hand.
    PreparedScenario prepared = prepare(scenario);  // the prior belief, the models, the team, the planner
    const MissionResult mission = run_mission(prepared.problem, *prepared.planner);
    const Evaluation evaluation = evaluate_mission(prepared.problem, mission, trials);
    const std::size_t k = evaluation.scan_at(end);
    print_value("evaluation_P_" + end_label + "_predicted", evaluation.predicted[k]);
    print_value("evaluation_P_" + end_label + "_empirical", evaluation.empirical[k]);
    print_value("evaluation_P_" + end_label + "_band_lower", evaluation.lower[k]);
    print_value("evaluation_P_" + end_label + "_band_upper", evaluation.upper[k]);
    print_value("evaluation_detected", evaluation.detected);
    // E[min(T, 300 s)]: the mean time to detection with the undetected counted at the end.
    print_value("evaluation_restricted_MTTD_predicted_s", evaluation.restricted_mttd_predicted);
    print_value("evaluation_restricted_MTTD_empirical_s", evaluation.restricted_mttd_empirical);
    // The largest |empirical − predicted| over all 300 scans, in standard errors (for reading only:
    // the maximum of 300 correlated deviations is larger than any one of them).
    print_value("evaluation_largest_z", evaluation.largest_z());
    write_evaluation_outputs(folder, "evaluation/", scenario, evaluation, trials);

    // --- Part B: three planners compared; each row is one planner flown once and evaluated.
    // planner_names(): the planners with_named_planner (and so compare_planners) can put in place of
    // the scenario's own, each with its default settings and laid by the default placement rules.
    std::cout << "planners:";
    for (const std::string& name : planner_names()) std::cout << " " << name;
    std::cout << "\n";
    const std::vector<std::string> planners{"greedy", "receding_horizon", "lawnmower"};
    const std::vector<ComparisonRow> rows = compare_planners({scenario}, planners, trials);

    std::vector<std::pair<std::string, const MissionResult*>> curves;
    for (const ComparisonRow& row : rows) {
      const std::size_t last = row.times.size() - 1;  // the row's values are at the report times
      const std::string suffix = "_" + row.planner;
      print_value("P_" + end_label + "_predicted" + suffix, row.predicted[last]);
      print_value("P_" + end_label + "_empirical" + suffix, row.empirical[last]);
      print_value("P_" + end_label + "_band_lower" + suffix, row.lower[last]);
      print_value("P_" + end_label + "_band_upper" + suffix, row.upper[last]);
      print_value("restricted_MTTD_empirical_s" + suffix, row.restricted_mttd_empirical);
      curves.emplace_back(row.planner, &row.mission);
    }
    const std::string table = comparison_markdown(rows);
    std::cout << "\n" << table << "\n";

    // The table and its figure, as `castaway compare` writes them, moved into place together.
    folder.write("compare.md", table);
    folder.write("compare.csv", comparison_csv(rows));
    folder.write(figure,
                 pod_comparison_figure(curves, scenario.name + ": greedy, receding horizon, lawnmower"));
    folder.commit();
    for (const char* name : {"compare.md", "compare.csv"})
      std::cout << "wrote " << (folder.path() / name).string() << "\n";
    std::cout << "wrote " << (folder.path() / figure).string() << "\n"
              << "wrote " << (folder.path() / "evaluation").string() << "/\n";

    // --- The checks.
    // (1) For every planner, the filter's P_300 lies within 4 binomial standard errors of the share of
    //     the 2000 trials detected by 300 s. A filter that is right fails one such check by chance
    //     with probability 6.3e-5 (|z| > 4, two-sided), so these four together with at most 2.5e-4;
    //     the seed fixes the draws, so the example passes or fails the same way on every run. (Whether
    //     P_300 also lies in the 95 % Wilson band is printed: that fails by chance one time in 20.)
    const auto agrees = [&](const std::string& what, double predicted, double empirical, double lower,
                            double upper) {
      const double z = (empirical - predicted) / standard_error(predicted, trials.trials);
      print_value("z_" + what, z);
      std::cout << what << ": predicted P_" << end_label
                << (predicted >= lower && predicted <= upper ? " in" : " outside") << " the 95 % band\n";
      check(std::abs(z) <= 4.0,
            what + ": the filter's P_" + end_label + " within 4 standard errors of the trials'");
    };
    agrees("evaluation", evaluation.predicted[k], evaluation.empirical[k], evaluation.lower[k],
           evaluation.upper[k]);
    for (const ComparisonRow& row : rows) {
      const std::size_t last = row.times.size() - 1;
      agrees(row.planner, row.predicted[last], row.empirical[last], row.lower[last], row.upper[last]);
    }
    // (2) compare_planners' greedy row is part A's search and trials again (the same planner, path and
    //     seed): the same numbers exactly.
    check(rows.front().planner == "greedy" && rows.front().predicted.back() == evaluation.predicted[k] &&
              rows.front().empirical.back() == evaluation.empirical[k],
          "the comparison's greedy row equals the evaluation by hand");
    // (3) docs/results.md, "Planner comparison at scale" (`castaway compare`, 2000 trials, seed 1):
    //     empirical P_300 on paper-static-greedy of greedy 0.930, receding horizon 0.930, lawnmower
    //     0.907, to the 3 decimals given (5e-4).
    const std::vector<double> published{0.930, 0.930, 0.907};
    for (std::size_t r = 0; r < rows.size(); ++r)
      check(std::abs(rows[r].empirical.back() - published[r]) <= 5e-4,
            rows[r].planner + ": empirical P_300 within 5e-4 of docs/results.md's comparison table");
  } catch (const std::exception& e) {
    std::cerr << "04_evaluate_and_compare: " << e.what() << "\n";
    return 1;
  }
  return example::exit_status();
}
