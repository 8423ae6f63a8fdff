// castaway: command-line client of the library. Exit status: 0 success, 1 run-time failure,
// 2 bad command line or scenario.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#ifdef CASTAWAY_WITH_MPI
#include <mpi.h>
#endif
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <vector>

#include "castaway/compare.hpp"
#include "castaway/report.hpp"
#include "castaway/scenario.hpp"

namespace {

//! Raised by SIGINT or SIGTERM: the mission stops before its next scan and the partial result is
//! written, marked as such. A second signal ends the process at once.
std::atomic<bool> stop_requested{false};

extern "C" void on_stop_signal(int signal_number) {
  if (stop_requested.exchange(true)) {
    std::signal(signal_number, SIG_DFL);
    std::raise(signal_number);
  }
}

void install_stop_handlers() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

//! Progress on standard error: a refreshing line on a terminal, a line per 10 % otherwise.
class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool enabled) : enabled_(enabled), tty_(::isatty(STDERR_FILENO) != 0) {}
  void operator()(const castaway::MissionProgress& p) {
    if (!enabled_) return;
    const int percent = 100 * p.step / p.total_steps;
    if (tty_) {
      if (percent == last_ && p.step != p.total_steps) return;
      std::fprintf(stderr, "\r  scan %d/%d  P = %.3f  %.1f s elapsed", p.step, p.total_steps,
                   p.cumulative_pod, p.elapsed_seconds);
      if (p.step == p.total_steps) std::fputc('\n', stderr);
    } else {
      if (percent / 10 == last_ / 10 && p.step != p.total_steps) return;
      std::fprintf(stderr, "  scan %d/%d  P = %.3f  %.1f s elapsed\n", p.step, p.total_steps,
                   p.cumulative_pod, p.elapsed_seconds);
    }
    last_ = percent;
  }

 private:
  bool enabled_;
  bool tty_;
  int last_ = -1;
};

//! Runs `body`, turning the exceptions a command may meet into a message and an exit status:
//! 2 for a bad scenario or an output directory that may not be replaced, 1 for anything else.
template <class Body>
int reporting_errors(Body&& body) {
  try {
    return body();
  } catch (const castaway::ScenarioError& e) {
    std::cerr << "castaway: error: " << e.what() << '\n';
    return 2;
  } catch (const castaway::OutputExists& e) {
    std::cerr << "castaway: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "castaway: error: " << e.what() << '\n';
    return 1;
  }
}

//! This process's place among the MPI ranks (one process, rank 0, without MPI).
struct Ranks {
  int index = 0;
  int count = 1;
  [[nodiscard]] bool leader() const { return index == 0; }
};

Ranks mpi_ranks() {
  Ranks r;
#ifdef CASTAWAY_WITH_MPI
  MPI_Comm_rank(MPI_COMM_WORLD, &r.index);
  MPI_Comm_size(MPI_COMM_WORLD, &r.count);
#endif
  return r;
}

//! Every rank ran its share of the trials; afterwards every rank holds them all (a trial another
//! rank ran is kTrialNotRun here, below every real value, so the maximum merges the shares).
void merge_trials(castaway::Evaluation& e, const castaway::MissionResult& mission, double dt,
                  double confidence) {
#ifdef CASTAWAY_WITH_MPI
  MPI_Allreduce(MPI_IN_PLACE, e.detection_time.data(), static_cast<int>(e.detection_time.size()), MPI_DOUBLE,
                MPI_MAX, MPI_COMM_WORLD);
  double slowest = e.seconds;
  MPI_Allreduce(MPI_IN_PLACE, &slowest, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  e.seconds = slowest;
#endif
  castaway::summarize(e, mission, dt, confidence);
}

//! `castaway evaluate`: each scenario flown once, then its Monte Carlo trials (split over the MPI
//! ranks when built with CASTAWAY_WITH_MPI; every rank flies the same deterministic mission).
int run_evaluations(const std::vector<castaway::Scenario>& scenarios, castaway::TrialOptions trials,
                    const std::string& out_dir, bool quiet) {
  const Ranks ranks = mpi_ranks();
  trials.partition_index = ranks.index;
  trials.partition_count = ranks.count;
  quiet = quiet || !ranks.leader();
  return reporting_errors([&] {
    for (const auto& scenario : scenarios) {
      if (!quiet) std::cerr << "castaway: flying " << scenario.name << " (" << scenario.source << ")\n";
      ProgressPrinter progress(!quiet);
      const auto prepared = castaway::prepare(scenario);
      castaway::MissionOptions options = castaway::mission_options(scenario);
      options.progress = std::ref(progress);
      const auto mission =
          castaway::run_mission(prepared.prior, prepared.motion, prepared.detection, scenario.vehicle,
                                scenario.start, *prepared.planner, options);
      if (!quiet) std::cerr << "castaway: " << trials.trials << " trials of " << scenario.name << "\n";
      auto e = castaway::evaluate_mission(prepared.prior, *prepared.motion, *prepared.detection, mission,
                                          scenario.dt, trials);
      merge_trials(e, mission, scenario.dt, trials.confidence);
      if (!ranks.leader()) continue;  // one set of outputs, from rank 0
      const auto dir = std::filesystem::path(out_dir) / scenario.name;
      std::filesystem::create_directories(dir);
      castaway::write_file_atomically(dir / "evaluation.json",
                                      castaway::evaluation_json(scenario, e, trials).dump(1) + "\n");
      castaway::draw_evaluation_figure(dir / "evaluation.png", e, scenario.name);
      if (quiet) continue;
      std::printf("%s: %d trials in %.2f s on %d process%s, %d detected\n", scenario.name.c_str(), e.trials,
                  e.seconds, ranks.count, ranks.count == 1 ? "" : "es", e.detected);
      std::printf("  %8s  %9s  %9s  %s\n", "time [s]", "predicted", "empirical", "95 % band");
      for (double t : scenario.report_times) {
        if (e.time.empty()) break;
        const std::size_t k = e.scan_at(t);
        std::printf("  %8.0f  %9.3f  %9.3f  [%.3f, %.3f]\n", e.time[k], e.predicted[k], e.empirical[k],
                    e.lower[k], e.upper[k]);
      }
      std::printf(
          "  mean time to detection within the search (undetected count the whole search): "
          "predicted %.1f s, trials %.1f ± %.1f s\n",
          e.restricted_mttd_predicted, e.restricted_mttd_empirical, e.restricted_mttd_standard_error);
      std::printf("  largest |empirical - predicted| = %.2f standard errors\n  outputs %s/\n", e.largest_z(),
                  dir.string().c_str());
    }
    return 0;
  });
}

//! `castaway compare`: planners × scenarios, a table (Markdown and CSV) and a P_k figure per scenario.
int run_comparison(const std::vector<castaway::Scenario>& scenarios, const std::vector<std::string>& planners,
                   const castaway::TrialOptions& trials, const std::string& out_dir, bool quiet) {
  return reporting_errors([&] {
    const auto rows = castaway::compare_planners(scenarios, planners, trials, [&](const std::string& name) {
      if (!quiet) std::cerr << "castaway: " << name << "\n";
    });
    std::ostringstream md, csv;
    md << "| scenario | planner | P at report times: predicted / empirical [95 % band] | MTTD within the "
          "search [s] | "
          "compute per simulated second [s] |\n| --- | --- | --- | --- | --- |\n";
    csv << "scenario,planner,time_s,predicted,empirical,lower,upper,restricted_mttd_s,restricted_mttd_se_s,"
           "compute_per_simulated_second\n";
    for (const auto& r : rows) {
      md << "| " << r.scenario << " | " << r.planner << " | ";
      for (std::size_t k = 0; k < r.times.size(); ++k) {
        char cell[160];
        std::snprintf(cell, sizeof cell, "%sP(%.0f) %.3f / %.3f [%.3f, %.3f]", k ? "; " : "", r.times[k],
                      r.predicted[k], r.empirical[k], r.lower[k], r.upper[k]);
        md << cell;
        csv << r.scenario << ',' << r.planner << ',' << r.times[k] << ',' << r.predicted[k] << ','
            << r.empirical[k] << ',' << r.lower[k] << ',' << r.upper[k] << ',' << r.restricted_mttd_empirical
            << ',' << r.restricted_mttd_standard_error << ',' << r.compute_per_simulated_second << '\n';
      }
      char tail[120];
      std::snprintf(tail, sizeof tail, " | %.1f ± %.1f | %.2e |\n", r.restricted_mttd_empirical,
                    r.restricted_mttd_standard_error, r.compute_per_simulated_second);
      md << tail;
    }
    std::filesystem::create_directories(out_dir);
    castaway::write_file_atomically(std::filesystem::path(out_dir) / "compare.md", md.str());
    castaway::write_file_atomically(std::filesystem::path(out_dir) / "compare.csv", csv.str());
    for (const auto& s : scenarios) {
      std::vector<std::pair<std::string, const castaway::MissionResult*>> runs;
      for (const auto& r : rows)
        if (r.scenario == s.name) runs.emplace_back(r.planner, &r.mission);
      castaway::draw_pod_comparison(std::filesystem::path(out_dir) / (s.name + ".png"), runs, s.name);
    }
    if (!quiet) std::cout << md.str() << "outputs " << out_dir << "/\n";
    return 0;
  });
}

}  // namespace

int run_command(int argc, char** argv);

int main(int argc, char** argv) {
#ifdef CASTAWAY_WITH_MPI
  MPI_Init(&argc, &argv);
  const int status = run_command(argc, argv);
  int worst = status;
  MPI_Allreduce(&status, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return worst;
#else
  return run_command(argc, argv);
#endif
}

int run_command(int argc, char** argv) {
  CLI::App app{
      "castaway: Bayesian search planning for a lost target (Bourgault, Furukawa & Durrant-Whyte 2003)"};
  app.require_subcommand(1);

  auto* run = app.add_subcommand("run", "Fly search missions and write their results");
  std::vector<std::string> scenario_paths;
  std::string out_dir;
  bool quiet = false;
  run->add_option("scenarios", scenario_paths,
                  "Scenario YAML files (docs/scenario.md); without one, the paper's static-target greedy "
                  "search of 300 s. With several, each writes to DIR/<name>/ and DIR/pod_comparison.png "
                  "plots their P_k together");
  run->add_option("--out,-o", out_dir,
                  "Output directory (default: out/<scenario name>, or out/ for several)");
  run->add_flag("--quiet,-q", quiet, "No progress or summary on the terminal");
  bool force = false;
  run->add_flag("--force,-f", force, "Replace the results already in the output directory");

  auto* evaluate = app.add_subcommand(
      "evaluate",
      "Fly each scenario's search, then check the filter against Monte Carlo trials of the truth");
  std::vector<std::string> evaluate_paths;
  castaway::TrialOptions trials;
  std::string evaluate_out = "out/evaluate";
  evaluate->add_option("scenarios", evaluate_paths, "Scenario YAML files; without one, the paper's scenario");
  evaluate->add_option("--trials,-n", trials.trials, "Monte Carlo trials per scenario")
      ->check(CLI::PositiveNumber);
  evaluate->add_option("--seed", trials.seed, "Seed of the trials (results do not depend on --threads)");
  evaluate->add_option("--threads", trials.threads, "Worker threads (0 = every hardware thread)")
      ->check(CLI::NonNegativeNumber);
  evaluate->add_option("--out,-o", evaluate_out, "Output directory: one folder per scenario");
  std::vector<std::string> evaluate_planners;
  evaluate
      ->add_option("--planners", evaluate_planners,
                   "Fly these planners (comma-separated, default settings and placement) instead of each "
                   "scenario's own")
      ->delimiter(',')
      ->check(CLI::IsMember(castaway::planner_names()));
  evaluate->add_flag("--quiet,-q", quiet, "No progress or summary on the terminal");
  evaluate->add_flag("--force,-f", force, "Replace the results already in the output directory");

  auto* compare = app.add_subcommand(
      "compare", "Fly several planners on several scenarios, check each with Monte Carlo trials, tabulate");
  std::vector<std::string> compare_paths;
  std::vector<std::string> planners{"greedy",         "expanding_square", "sector",
                                    "parallel_track", "lawnmower",        "random_walk"};
  int random_scenarios = 0;
  castaway::TrialOptions compare_trials;
  compare_trials.trials = 2000;
  std::string compare_out = "out/compare";
  compare->add_option("scenarios", compare_paths, "Scenario YAML files; without one, the paper's scenario");
  compare->add_option("--planners", planners, "Planners to compare (comma-separated)")
      ->delimiter(',')
      ->check(CLI::IsMember(castaway::planner_names()));
  compare->add_option("--random", random_scenarios, "Randomised variants of each scenario to add")
      ->check(CLI::NonNegativeNumber);
  compare->add_option("--seed", compare_trials.seed, "Seed of the randomised scenarios and of the trials");
  compare->add_option("--trials,-n", compare_trials.trials, "Monte Carlo trials per planner and scenario")
      ->check(CLI::PositiveNumber);
  compare->add_option("--threads", compare_trials.threads, "Worker threads (0 = every hardware thread)")
      ->check(CLI::NonNegativeNumber);
  compare->add_option("--out,-o", compare_out, "Output directory");
  compare->add_flag("--quiet,-q", quiet, "No progress or table on the terminal");
  compare->add_flag("--force,-f", force, "Replace the results already in the output directory");

  auto* show =
      app.add_subcommand("scenario", "Print the embedded paper scenario as YAML (a template to edit)");

  CLI11_PARSE(app, argc, argv);
  // Under mpirun only `evaluate` shares its work; every other command runs once, on rank 0.
  if (!evaluate->parsed() && !mpi_ranks().leader()) return 0;

  if (show->parsed()) {
    std::cout << castaway::paper_scenario_text();
    return 0;
  }

  // Parsing validates everything, the prior's mass on the grid included, before any run or output.
  std::vector<castaway::Scenario> scenarios;
  if (evaluate->parsed()) scenario_paths = evaluate_paths;
  if (compare->parsed()) scenario_paths = compare_paths;
  try {
    if (scenario_paths.empty()) scenarios.push_back(castaway::paper_scenario());
    for (const auto& path : scenario_paths) scenarios.push_back(castaway::load_scenario_file(path));
  } catch (const castaway::ScenarioError& e) {
    std::cerr << "castaway: error: " << e.what() << '\n';
    return 2;
  }
  if (evaluate->parsed() || compare->parsed()) {
    try {
      castaway::check_output_directory(evaluate->parsed() ? evaluate_out : compare_out, force);
    } catch (const castaway::OutputExists& e) {
      std::cerr << "castaway: error: " << e.what() << '\n';
      return 2;
    }
  }
  if (evaluate->parsed()) {
    if (!evaluate_planners.empty()) {
      std::vector<castaway::Scenario> flown;
      for (const auto& s : scenarios)
        for (const auto& p : evaluate_planners) flown.push_back(castaway::with_named_planner(s, p));
      scenarios = std::move(flown);
    }
    return run_evaluations(scenarios, trials, evaluate_out, quiet);
  }
  if (compare->parsed()) {
    const std::size_t given = scenarios.size();
    for (std::size_t k = 0; k < given; ++k) {
      const auto extra =
          castaway::randomized_scenarios(scenarios[k], random_scenarios, compare_trials.seed + k);
      scenarios.insert(scenarios.end(), extra.begin(), extra.end());
    }
    return run_comparison(scenarios, planners, compare_trials, compare_out, quiet);
  }
  const bool several = scenarios.size() > 1;
  if (out_dir.empty()) out_dir = several ? "out" : "out/" + scenarios.front().name;

  auto directory_of = [&](std::size_t k) {
    return several ? std::filesystem::path(out_dir) / scenarios[k].name : std::filesystem::path(out_dir);
  };
  try {
    for (std::size_t k = 0; k < scenarios.size(); ++k)
      castaway::check_output_directory(directory_of(k), force);
    if (several && !force && std::filesystem::exists(std::filesystem::path(out_dir) / "pod_comparison.png"))
      throw castaway::OutputExists(out_dir + ": holds earlier results; choose another --out or pass --force");
  } catch (const castaway::OutputExists& e) {
    std::cerr << "castaway: error: " << e.what() << '\n';
    return 2;
  }
  install_stop_handlers();
  bool interrupted = false;
  return reporting_errors([&] {
    std::vector<castaway::MissionResult> results;
    for (const auto& scenario : scenarios) {
      if (stop_requested) break;
      ProgressPrinter progress(!quiet);
      if (!quiet) std::cerr << "castaway: running " << scenario.name << " (" << scenario.source << ")\n";
      results.push_back(castaway::run_scenario(scenario, std::ref(progress), &stop_requested));
      interrupted = interrupted || results.back().interrupted;
    }
    scenarios.resize(results.size());  // an interrupt may leave scenarios not flown
    std::vector<std::pair<std::string, const castaway::MissionResult*>> runs;
    for (std::size_t k = 0; k < scenarios.size(); ++k) {
      const auto dir = directory_of(k);
      castaway::write_mission_outputs(dir, scenarios[k], results[k]);
      runs.emplace_back(scenarios[k].name, &results[k]);
      if (!quiet)
        std::cout << castaway::brief_report(scenarios[k], results[k]) << "outputs    " << dir.string()
                  << "/\n";
    }
    if (several && !results.empty()) {
      castaway::draw_pod_comparison(std::filesystem::path(out_dir) / "pod_comparison.png", runs,
                                    std::to_string(runs.size()) + " searches compared");
      if (!quiet) std::cout << "comparison " << out_dir << "/pod_comparison.png\n";
    }
    if (interrupted) {
      std::cerr << "castaway: interrupted: partial results written, marked \"interrupted\": true\n";
      return 130;
    }
    return 0;
  });
}
