// castaway: command-line client of the library. Exit status: 0 success, 1 run-time failure,
// 2 bad command line or scenario.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <filesystem>
#include <optional>
#include <vector>

#include "castaway/report.hpp"
#include "castaway/scenario.hpp"

namespace {

//! Progress on standard error: a refreshing line on a terminal, a line per 10 % otherwise.
class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool enabled) : enabled_(enabled), tty_(::isatty(STDERR_FILENO) != 0) {}
  void operator()(const castaway::MissionProgress& p) {
    if (!enabled_) return;
    const int percent = 100 * p.step / p.total_steps;
    if (tty_) {
      if (percent == last_ && p.step != p.total_steps) return;
      std::fprintf(stderr, "\r  scan %d/%d  P = %.3f  %.1f s elapsed", p.step, p.total_steps, p.cumulative_pod,
                   p.elapsed_seconds);
      if (p.step == p.total_steps) std::fputc('\n', stderr);
    } else {
      if (percent / 10 == last_ / 10 && p.step != p.total_steps) return;
      std::fprintf(stderr, "  scan %d/%d  P = %.3f  %.1f s elapsed\n", p.step, p.total_steps, p.cumulative_pod,
                   p.elapsed_seconds);
    }
    last_ = percent;
  }

 private:
  bool enabled_;
  bool tty_;
  int last_ = -1;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"castaway: Bayesian search planning for a lost target (Bourgault, Furukawa & Durrant-Whyte 2003)"};
  app.require_subcommand(1);

  auto* run = app.add_subcommand("run", "Fly search missions and write their results");
  std::vector<std::string> scenario_paths;
  std::string out_dir;
  bool quiet = false;
  run->add_option("scenarios", scenario_paths,
                  "Scenario YAML files (docs/scenario.md); without one, the paper's static-target greedy "
                  "search of 300 s. With several, each writes to DIR/<name>/ and DIR/pod_comparison.png "
                  "plots their P_k together");
  run->add_option("--out,-o", out_dir, "Output directory (default: out/<scenario name>, or out/ for several)");
  run->add_flag("--quiet,-q", quiet, "No progress or summary on the terminal");

  auto* show = app.add_subcommand("scenario", "Print the embedded paper scenario as YAML (a template to edit)");

  CLI11_PARSE(app, argc, argv);

  if (show->parsed()) {
    std::cout << castaway::paper_scenario_text();
    return 0;
  }

  // Parsing validates everything, the prior's mass on the grid included, before any run or output.
  std::vector<castaway::Scenario> scenarios;
  try {
    if (scenario_paths.empty()) scenarios.push_back(castaway::paper_scenario());
    for (const auto& path : scenario_paths) scenarios.push_back(castaway::load_scenario_file(path));
  } catch (const castaway::ScenarioError& e) {
    std::cerr << "castaway: error: " << e.what() << '\n';
    return 2;
  }
  const bool several = scenarios.size() > 1;
  if (out_dir.empty()) out_dir = several ? "out" : "out/" + scenarios.front().name;

  try {
    std::vector<castaway::MissionResult> results;
    for (const auto& scenario : scenarios) {
      ProgressPrinter progress(!quiet);
      if (!quiet) std::cerr << "castaway: running " << scenario.name << " (" << scenario.source << ")\n";
      results.push_back(castaway::run_scenario(scenario, std::ref(progress)));
    }
    std::vector<std::pair<std::string, const castaway::MissionResult*>> runs;
    for (std::size_t k = 0; k < scenarios.size(); ++k) {
      const auto dir = several ? std::filesystem::path(out_dir) / scenarios[k].name : std::filesystem::path(out_dir);
      castaway::write_mission_outputs(dir, scenarios[k], results[k]);
      runs.emplace_back(scenarios[k].name, &results[k]);
      if (!quiet) std::cout << castaway::brief_report(scenarios[k], results[k]) << "outputs    " << dir.string() << "/\n";
    }
    if (several) {
      castaway::draw_pod_comparison(std::filesystem::path(out_dir) / "pod_comparison.png", runs,
                                    std::to_string(runs.size()) + " searches compared");
      if (!quiet) std::cout << "comparison " << out_dir << "/pod_comparison.png\n";
    }
  } catch (const castaway::ScenarioError& e) {
    std::cerr << "castaway: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "castaway: error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
