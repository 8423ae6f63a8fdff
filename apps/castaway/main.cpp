// castaway: command-line client of the library. Exit status: 0 success, 1 run-time failure,
// 2 bad command line or scenario.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <optional>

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

  auto* run = app.add_subcommand("run", "Fly a search mission and write its results");
  std::string scenario_path;
  std::string out_dir;
  bool quiet = false;
  run->add_option("scenario", scenario_path,
                  "Scenario YAML file (docs/scenario.md); without one, the paper's static-target greedy "
                  "search of 300 s");
  run->add_option("--out,-o", out_dir, "Output directory (default: out/<scenario name>)");
  run->add_flag("--quiet,-q", quiet, "No progress or summary on the terminal");

  auto* show = app.add_subcommand("scenario", "Print the embedded paper scenario as YAML (a template to edit)");

  CLI11_PARSE(app, argc, argv);

  if (show->parsed()) {
    std::cout << castaway::paper_scenario_text();
    return 0;
  }

  castaway::Scenario scenario;
  try {
    // Parsing validates everything, the prior's mass on the grid included, before any output.
    scenario = scenario_path.empty() ? castaway::paper_scenario() : castaway::load_scenario_file(scenario_path);
  } catch (const castaway::ScenarioError& e) {
    std::cerr << "castaway: error: " << e.what() << '\n';
    return 2;
  }
  if (out_dir.empty()) out_dir = "out/" + scenario.name;

  try {
    ProgressPrinter progress(!quiet);
    if (!quiet) std::cerr << "castaway: running " << scenario.name << " (" << scenario.source << ")\n";
    const auto result = castaway::run_scenario(scenario, std::ref(progress));
    castaway::write_mission_outputs(out_dir, scenario, result);
    if (!quiet) std::cout << castaway::brief_report(scenario, result) << "outputs    " << out_dir << "/\n";
  } catch (const castaway::ScenarioError& e) {
    std::cerr << "castaway: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "castaway: error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
