// The castaway command line: commands, their options, the output folders they write and the
// exit status they end with (cli.hpp).
#include "cli.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <charconv>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <new>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "serve.hpp"
#ifdef CASTAWAY_WITH_MPI
#include <mpi.h>
#endif

#include "castaway/report/output.hpp"
#include "castaway/report/report.hpp"
#include "castaway/scenario/compare.hpp"
#include "castaway/scenario/resources.hpp"
#include "castaway/scenario/scenario.hpp"

namespace castaway::cli {
namespace {

namespace fs = std::filesystem;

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
  stop_requested = false;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

void print_error(std::string_view message) {
  std::cerr << "castaway: error: " << printable(message) << '\n' << std::flush;
}

//! Progress on standard error: a refreshing line on a terminal (each per cent, and each second);
//! otherwise a line at the first scan, at each 10 %, at the last, and at least once a minute, so
//! that a long search shows it is alive.
class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool enabled) : enabled_(enabled), tty_(::isatty(STDERR_FILENO) != 0) {}
  void operator()(const MissionProgress& p) {
    if (!enabled_) return;
    const int percent = static_cast<int>(100LL * p.step / std::max(1, p.total_steps));
    const bool last = p.step == p.total_steps;
    const bool first = last_percent_ < 0;
    if (tty_) {
      if (!first && !last && percent == last_percent_ && p.elapsed_seconds < printed_at_ + 1.0) return;
      std::fprintf(stderr, "\r  scan %d/%d  P = %.3f  %.1f s elapsed", p.step, p.total_steps,
                   p.cumulative_pod, p.elapsed_seconds);
      if (last) std::fputc('\n', stderr);
    } else {
      if (!first && !last && percent / 10 == last_percent_ / 10 && p.elapsed_seconds < printed_at_ + 60.0)
        return;
      std::fprintf(stderr, "  scan %d/%d  P = %.3f  %.1f s elapsed\n", p.step, p.total_steps,
                   p.cumulative_pod, p.elapsed_seconds);
    }
    last_percent_ = percent;
    printed_at_ = p.elapsed_seconds;
  }

 private:
  bool enabled_;
  bool tty_;
  int last_percent_ = -1;
  double printed_at_ = 0.0;
};

//! Runs `body`, turning the exceptions a command may meet into a message and an exit status.
template <class Body>
int reporting_errors(Body&& body) {
  try {
    return body();
  } catch (const ScenarioError& e) {
    print_error(e.what());
    return kRefused;
  } catch (const OutputRefused& e) {
    print_error(e.what());
    return kRefused;
  } catch (const std::bad_alloc&) {
    print_error("out of memory");
    return kRunFailure;
  } catch (const std::exception& e) {
    print_error(e.what());
    return kRunFailure;
  }
}

// ---------------------------------------------------------------------------------------------
// MPI: every rank goes through the same collective steps, so that one failing rank ends them all.

struct Ranks {
  int index = 0;
  int count = 1;
  [[nodiscard]] bool leader() const { return index == 0; }
};

#ifdef CASTAWAY_WITH_MPI
//! Whether this process takes part in MPI (main() initialised it: started by a launcher).
bool under_mpi() {
  int initialised = 0;
  MPI_Initialized(&initialised);
  return initialised != 0;
}
#endif

Ranks mpi_ranks() {
  Ranks r;
#ifdef CASTAWAY_WITH_MPI
  if (!under_mpi()) return r;
  MPI_Comm_rank(MPI_COMM_WORLD, &r.index);
  MPI_Comm_size(MPI_COMM_WORLD, &r.count);
#endif
  return r;
}

//! The worst status over the ranks: every rank learns whether any failed. A rank that did not fail
//! says why it stops.
int agree(int status) {
#ifdef CASTAWAY_WITH_MPI
  if (!under_mpi()) return status;
  int worst = status;
  MPI_Allreduce(&status, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (worst != kSuccess && status == kSuccess) {
    const Ranks r = mpi_ranks();
    std::cerr << "castaway: error: stopped (MPI rank " << r.index << " of " << r.count
              << "): another process failed; its message says why\n";
  }
  return worst;
#else
  return status;
#endif
}

//! The same work on every rank: the ranks must have been given the same command line and the same
//! scenario texts, else their trials would not merge into one result.
int agree_on_work(const std::string& work) {
#ifdef CASTAWAY_WITH_MPI
  if (!under_mpi()) return kSuccess;
  const std::uint64_t mine = std::hash<std::string>{}(work);
  std::uint64_t lowest = mine, highest = mine;
  MPI_Allreduce(&mine, &lowest, 1, MPI_UINT64_T, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(&mine, &highest, 1, MPI_UINT64_T, MPI_MAX, MPI_COMM_WORLD);
  if (lowest != highest) {
    if (mpi_ranks().leader())
      print_error(
          "the MPI processes were given different commands or scenarios: every process of castaway "
          "evaluate must run the same one");
    return kRefused;
  }
#else
  (void)work;
#endif
  return kSuccess;
}

//! Every rank holds all the trials afterwards (a trial another rank ran is kTrialNotRun there,
//! below every real value, so the maximum merges the shares).
void merge_trials(Evaluation& e, const MissionResult& mission, double dt, double confidence) {
#ifdef CASTAWAY_WITH_MPI
  if (!under_mpi()) {
    summarize(e, mission, dt, confidence);
    return;
  }
  MPI_Allreduce(MPI_IN_PLACE, e.detection_time.data(), static_cast<int>(e.detection_time.size()), MPI_DOUBLE,
                MPI_MAX, MPI_COMM_WORLD);
  double slowest = e.seconds;
  MPI_Allreduce(MPI_IN_PLACE, &slowest, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  e.seconds = slowest;
#endif
  summarize(e, mission, dt, confidence);
}

//! The variables MPI launchers give their processes: the size of the job.
constexpr const char* kLauncherSizes[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE",
                                          "MV2_COMM_WORLD_SIZE"};

//! A castaway built without MPI but started by mpirun would run K copies of the whole command, all
//! writing the same files: the launchers' environment gives it away.
int refuse_mpi_launch_without_mpi() {
#ifndef CASTAWAY_WITH_MPI
  for (const char* variable : kLauncherSizes) {
    const char* value = std::getenv(variable);
    if (value == nullptr) continue;
    const long size = std::strtol(value, nullptr, 10);
    if (size > 1) {
      print_error("started as one of " + std::to_string(size) + " MPI processes (" + variable +
                  "), but this castaway was built without MPI: every process would run the whole command "
                  "and write the same files. Run it without mpirun, or build it with -DCASTAWAY_WITH_MPI=ON");
      return kRefused;
    }
  }
#endif
  return kSuccess;
}

// ---------------------------------------------------------------------------------------------
// Options

//! A seed: a decimal integer in [0, 2^64 − 1], nothing else (no sign, no clamping).
const CLI::Validator kSeed(
    [](std::string& text) -> std::string {
      std::uint64_t value = 0;
      const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
      const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
      if (!digits || result.ec != std::errc{} || result.ptr != text.data() + text.size())
        return "must be an integer in [0, 18446744073709551615] (got " + text + ")";
      return {};
    },
    "SEED in [0, 2^64 - 1]");

std::uint64_t seed_value(const std::string& text) {
  std::uint64_t value = 0;
  std::from_chars(text.data(), text.data() + text.size(), value);
  return value;
}

std::vector<std::string> distinct(const std::vector<std::string>& names) {
  std::vector<std::string> out;
  for (const auto& n : names)
    if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  return out;
}

//! Every check a scenario can fail before it flies, beyond those of parsing (a pattern whose sensor
//! sweeps nothing, a kernel with no mass): prepared and thrown away.
void check_before_flying(const Scenario& scenario) { (void)prepare(scenario); }

//! Refuses searches this process cannot finish: one that would not fit in its memory, or (unless
//! `allow_long`) searches estimated to take more than a day, each or together.
void check_estimates(const std::vector<Scenario>& scenarios, int trials, int threads, bool allow_long) {
  const MemoryLimit limit = memory_limit();
  const double max_seconds = allow_long ? 0.0 : kLongRunSeconds;
  double total = 0.0;
  for (const auto& s : scenarios) {
    const WorkEstimate e = estimate_work(s, trials, threads);
    check_work(s, e, limit, max_seconds);
    total += e.seconds;
  }
  if (max_seconds > 0.0 && total > max_seconds) {
    throw ScenarioError(
        scenarios.front().source, 0, "mission.duration",
        "these " + std::to_string(scenarios.size()) + " searches would take about " + format_duration(total) +
            " together on a machine like castaway's test machine, more "
            "than " +
            format_duration(max_seconds) + ": fly fewer, or pass --allow-long-run to start them anyway");
  }
}

//! Standard output is where results go: a failed write (a full disk, a closed pipe) is a failure.
int check_standard_output(int status) {
  std::cout.flush();
  const bool failed = std::fflush(stdout) != 0 || std::ferror(stdout) != 0 || !std::cout;
  if (!failed) return status;
  print_error(std::string("standard output: write failed: ") + std::strerror(errno != 0 ? errno : EIO));
  return status == kSuccess ? kRunFailure : status;
}

// ---------------------------------------------------------------------------------------------
// Commands

struct Flown {
  Scenario scenario;
  std::string folder;  //!< relative to the output folder: "<name>" or "<name>/<planner>"
};

//! `castaway evaluate`: each scenario flown once, then its Monte Carlo trials (split over the MPI
//! ranks when built with CASTAWAY_WITH_MPI; every rank flies the same deterministic mission).
int evaluate(const std::vector<Flown>& flown, TrialOptions trials, OutputFolder* folder, bool quiet) {
  const Ranks ranks = mpi_ranks();
  trials.partition_index = ranks.index;
  trials.partition_count = ranks.count;
  quiet = quiet || !ranks.leader();
  // Every rank takes each step below, in this order, whatever fails where: a failure is agreed on
  // at the next agree() and ends every rank there.
  for (const Flown& f : flown) {
    const Scenario& scenario = f.scenario;
    const std::string& where = f.folder;
    Evaluation e;
    MissionResult mission;
    int status = reporting_errors([&] {
      if (!quiet)
        std::cerr << "castaway: flying " << printable(scenario.name) << " (" << printable(scenario.source)
                  << ")\n";
      ProgressPrinter progress(!quiet);
      auto prepared = prepare(scenario);
      prepared.problem.options.progress = std::ref(progress);
      mission = run_mission(prepared.problem, *prepared.planner);
      if (!quiet)
        std::cerr << "castaway: " << trials.trials << " trials of " << printable(scenario.name) << "\n";
      e = evaluate_mission(prepared.problem, mission, trials);
      return kSuccess;
    });
    if ((status = agree(status)) != kSuccess) return status;
    merge_trials(e, mission, scenario.dt, trials.confidence);
    if (ranks.leader()) {
      status = reporting_errors([&] {
        write_evaluation_outputs(*folder, where + "/", scenario, e, trials);
        return kSuccess;
      });
    }
    if ((status = agree(status)) != kSuccess) return status;
    if (quiet) continue;
    std::cout << evaluation_report(scenario, e, ranks.count) << "  outputs "
              << printable((folder->path() / where).string()) << "/\n";
  }
  int status = kSuccess;
  if (ranks.leader())
    status = reporting_errors([&] {
      folder->commit();
      return kSuccess;
    });
  return agree(status);
}

//! `castaway compare`: planners × scenarios, a table (Markdown and CSV) and a P_k figure per scenario.
int compare(const std::vector<Scenario>& scenarios, const std::vector<std::string>& planners,
            const TrialOptions& trials, OutputFolder& folder, bool quiet) {
  return reporting_errors([&] {
    const auto rows = compare_planners(scenarios, planners, trials, [&](const std::string& name) {
      if (!quiet) std::cerr << "castaway: " << printable(name) << "\n";
    });
    const std::string md = comparison_markdown(rows);
    folder.write("compare.md", md);
    folder.write("compare.csv", comparison_csv(rows));
    for (const auto& s : scenarios) {
      std::vector<std::pair<std::string, const MissionResult*>> runs;
      for (const auto& r : rows)
        if (r.scenario == s.name) runs.emplace_back(r.planner, &r.mission);
      folder.write(output_name(s.name) + ".png", pod_comparison_figure(runs, s.name));
    }
    folder.commit();
    if (!quiet) std::cout << md << "outputs " << printable(folder.path().string()) << "/\n";
    return kSuccess;
  });
}

//! `castaway run`: each scenario flown, its results written; with several, a figure of their P_k.
int fly(const std::vector<Scenario>& scenarios, OutputFolder& folder, bool quiet) {
  const bool several = scenarios.size() > 1;
  install_stop_handlers();
  bool interrupted = false;
  return reporting_errors([&] {
    std::vector<MissionResult> results;
    for (const auto& scenario : scenarios) {
      if (stop_requested) break;
      ProgressPrinter progress(!quiet);
      if (!quiet)
        std::cerr << "castaway: running " << printable(scenario.name) << " (" << printable(scenario.source)
                  << ")\n";
      results.push_back(run_scenario(scenario, std::ref(progress), &stop_requested));
      interrupted = interrupted || results.back().interrupted;
    }
    if (results.empty()) {  // stopped before the first scan: the earlier results stay as they were
      std::cerr << "castaway: interrupted before the first scan: nothing written\n";
      return kInterrupted;
    }
    // An interrupt may leave scenarios not flown: their results are not written.
    std::vector<std::pair<std::string, const MissionResult*>> runs;
    std::vector<std::string> extra(results.size());
    for (std::size_t k = 0; k < results.size(); ++k) {
      const std::string prefix = several ? output_name(scenarios[k].name) + "/" : "";
      extra[k] = write_mission_outputs(folder, prefix, scenarios[k], results[k]);
      runs.emplace_back(scenarios[k].name, &results[k]);
    }
    if (several)
      folder.write("pod_comparison.png",
                   pod_comparison_figure(runs, std::to_string(runs.size()) + " searches compared"));
    folder.commit();
    for (std::size_t k = 0; k < results.size() && !quiet; ++k) {
      const fs::path dir = several ? folder.path() / output_name(scenarios[k].name) : folder.path();
      std::cout << brief_report(scenarios[k], results[k]) << extra[k] << "outputs    "
                << printable(dir.string()) << "/\n";
    }
    if (several && !quiet)
      std::cout << "comparison " << printable((folder.path() / "pod_comparison.png").string()) << "\n";
    if (interrupted) {
      std::cerr << "castaway: interrupted: partial results written, marked \"interrupted\": true\n";
      return kInterrupted;
    }
    return kSuccess;
  });
}

//! The scenarios named on the command line, or the embedded paper scenario; each checked before
//! anything flies.
std::vector<Scenario> load_scenarios(const std::vector<std::string>& paths) {
  std::vector<Scenario> scenarios;
  if (paths.empty()) scenarios.push_back(paper_scenario());
  for (const auto& path : paths) scenarios.push_back(load_scenario_file(path));
  return scenarios;
}

std::vector<std::string> names_of(const std::vector<Scenario>& scenarios) {
  std::vector<std::string> names;
  for (const auto& s : scenarios) names.push_back(s.name);
  return names;
}

int run_commands(int argc, char** argv) {
  CLI::App app{
      "castaway: Bayesian search planning for a lost target (Bourgault, Furukawa & Durrant-Whyte 2003).\n"
      "Exit status: 0 success, 1 failure while running, 2 refused (bad command line, scenario or output "
      "folder), 130 interrupted (partial results written)"};
  app.set_version_flag("--version", std::string("castaway ") + CASTAWAY_VERSION,
                       "Print the version and exit");
  app.require_subcommand(1);

  auto* run = app.add_subcommand("run", "Fly search missions and write their results");
  std::vector<std::string> scenario_paths;
  std::string out_dir;
  bool quiet = false;
  bool force = false;
  run->add_option("scenarios", scenario_paths,
                  "Scenario YAML files (docs/scenario.md); without one, the paper's static-target greedy "
                  "search of 300 s. With several, each writes to DIR/<name>/ and DIR/pod_comparison.png "
                  "plots their P_k together");
  run->add_option("--out,-o", out_dir, "Output folder (default: out/<scenario name>, or out/ for several)");
  run->add_flag("--quiet,-q", quiet, "No progress or summary on the terminal");
  run->add_flag("--force,-f", force, "Replace the results castaway wrote earlier in the output folder");
  bool allow_long = false;
  const char* const allow_long_help = "Start searches estimated to take more than a day";
  run->add_flag("--allow-long-run", allow_long, allow_long_help);

  const auto trial_options = [](CLI::App* command, TrialOptions& trials, std::string& seed) {
    command->add_option("--trials,-n", trials.trials, "Monte Carlo trials per scenario")
        ->check(CLI::Range(1, TrialOptions::kMaxTrials));
    command
        ->add_option("--seed", seed, "Seed, an integer in [0, 2^64 - 1] (results do not depend on --threads)")
        ->check(kSeed);
    command->add_option("--threads", trials.threads, "Worker threads (0 = every hardware thread)")
        ->check(CLI::Range(0, TrialOptions::kMaxThreads));
  };

  auto* evaluate_command = app.add_subcommand(
      "evaluate",
      "Fly each scenario's search, then check the filter against Monte Carlo trials of the truth");
  std::vector<std::string> evaluate_paths;
  TrialOptions trials;
  std::string evaluate_seed = "1";
  std::string evaluate_out = "out/evaluate";
  evaluate_command->add_option("scenarios", evaluate_paths,
                               "Scenario YAML files; without one, the paper's scenario");
  trial_options(evaluate_command, trials, evaluate_seed);
  evaluate_command->add_option("--out,-o", evaluate_out, "Output folder: one folder per scenario");
  std::vector<std::string> evaluate_planners;
  evaluate_command
      ->add_option("--planners", evaluate_planners,
                   "Fly these planners (comma-separated, default settings and placement) instead of each "
                   "scenario's own")
      ->delimiter(',')
      ->check(CLI::IsMember(planner_names()));
  evaluate_command->add_flag("--quiet,-q", quiet, "No progress or summary on the terminal");
  evaluate_command->add_flag("--force,-f", force,
                             "Replace the results castaway wrote earlier in the output folder");
  evaluate_command->add_flag("--allow-long-run", allow_long, allow_long_help);

  auto* compare_command = app.add_subcommand(
      "compare", "Fly several planners on several scenarios, check each with Monte Carlo trials, tabulate");
  std::vector<std::string> compare_paths;
  std::vector<std::string> planners{"greedy",         "expanding_square", "sector",
                                    "parallel_track", "lawnmower",        "random_walk"};
  int random_scenarios = 0;
  TrialOptions compare_trials;
  compare_trials.trials = 2000;
  std::string compare_seed = "1";
  std::string compare_out = "out/compare";
  compare_command->add_option("scenarios", compare_paths,
                              "Scenario YAML files; without one, the paper's scenario");
  compare_command->add_option("--planners", planners, "Planners to compare (comma-separated)")
      ->delimiter(',')
      ->check(CLI::IsMember(planner_names()));
  compare_command->add_option("--random", random_scenarios, "Randomised variants of each scenario to add")
      ->check(CLI::Range(0, kMaxRandomVariants));
  trial_options(compare_command, compare_trials, compare_seed);
  compare_command->add_option("--out,-o", compare_out, "Output folder");
  compare_command->add_flag("--quiet,-q", quiet, "No progress or table on the terminal");
  compare_command->add_flag("--force,-f", force,
                            "Replace the results castaway wrote earlier in the output folder");
  compare_command->add_flag("--allow-long-run", allow_long, allow_long_help);

  auto* show =
      app.add_subcommand("scenario", "Print the embedded paper scenario as YAML (a template to edit)");

  ServeOptions serving;
  std::string serve_out;
  auto* serve_command = app.add_subcommand(
      "serve",
      "Run one search live with the search console, a web page that shows it and takes the coordinator's "
      "inputs (docs/console.md). Listens on 127.0.0.1; stop with Ctrl-C (the input log keeps everything)");
  serve_command->add_option("scenario", serving.scenario, "Scenario YAML file (default: the paper's search)")
      ->check(CLI::ExistingFile);
  serve_command->add_option("--port,-p", serving.port, "TCP port (0: any free one, printed)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  serve_command
      ->add_option("--speed", serving.speed, "Mission clock, times real time (0: paused, step on request)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, ServeOptions::kMaxSpeed));
  serve_command
      ->add_option("--host", serving.host,
                   "Interface to listen on (another than loopback needs --allow-remote)")
      ->capture_default_str();
  serve_command->add_flag("--allow-remote", serving.allow_remote,
                          "Listen beyond this machine (anyone who reaches it can change the search)");
  serve_command->add_option("--out,-o", serve_out,
                            "Output folder for the input log (default: out/<scenario name>-live)");
  serve_command->add_flag("--resume", serving.resume,
                          "Go on with the search whose log the output folder holds");
  serve_command->add_option("--console", serving.console,
                            "Folder of the console's page (default: as built or installed)");
  serve_command->add_flag("--quiet,-q", serving.quiet, "Print only the address and errors");

  // Every rank takes the same collective steps (agree, agree_on_work) before any returns.
  int setup = kSuccess;
  bool done = false;  // the command line asked only for help, or could not be read
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    setup = app.exit(e) == 0 ? kSuccess : kRefused;
    done = true;
  }
  if (!done) setup = refuse_mpi_launch_without_mpi();
  if (!done && setup == kSuccess && serve_command->parsed()) {
    if (mpi_ranks().count > 1) {
      print_error("serve runs one search on one process: start it without mpirun");
      return kRefused;
    }
    serving.out = serve_out;
    return serve(serving);
  }

  // Everything is checked before anything flies or is written: the scenarios (parsing validates
  // the prior's mass on the grid too, and check_before_flying the rest), the names they write
  // under, and the output folder, which is then held until the results are in place.
  const Ranks ranks = mpi_ranks();
  const std::vector<std::string>& paths = evaluate_command->parsed()  ? evaluate_paths
                                          : compare_command->parsed() ? compare_paths
                                                                      : scenario_paths;
  std::vector<Scenario> scenarios;
  std::vector<Flown> flown;
  std::optional<OutputFolder> folder;
  if (!done && setup == kSuccess && !show->parsed())
    setup = reporting_errors([&] {
      scenarios = load_scenarios(paths);
      check_distinct_output_names(names_of(scenarios), "scenarios");
      if (evaluate_command->parsed()) {
        trials.seed = seed_value(evaluate_seed);
        trials.validate();
        const auto chosen = distinct(evaluate_planners);
        for (const auto& s : scenarios) {
          if (chosen.empty()) flown.push_back({s, output_name(s.name)});
          for (const auto& p : chosen)
            flown.push_back({with_named_planner(s, p), output_name(s.name) + "/" + p});
        }
        for (const auto& f : flown) check_before_flying(f.scenario);
        std::vector<Scenario> all;
        for (const auto& f : flown) all.push_back(f.scenario);
        check_estimates(all, trials.trials, trials.resolved_threads(), allow_long);
        std::vector<std::string> entries;
        for (const auto& s : scenarios) entries.push_back(output_name(s.name));
        if (ranks.leader()) folder.emplace(evaluate_out, entries, force);
      } else if (compare_command->parsed()) {
        compare_trials.seed = seed_value(compare_seed);
        compare_trials.validate();
        planners = distinct(planners);
        const std::size_t given = scenarios.size();
        for (std::size_t k = 0; k < given; ++k) {
          const auto extra = randomized_scenarios(scenarios[k], random_scenarios, compare_trials.seed + k);
          scenarios.insert(scenarios.end(), extra.begin(), extra.end());
        }
        check_distinct_output_names(names_of(scenarios), "scenarios");
        std::vector<Scenario> all;
        for (const auto& s : scenarios)
          for (const auto& p : planners) all.push_back(with_named_planner(s, p));
        for (const auto& s : all) check_before_flying(s);
        check_estimates(all, compare_trials.trials, compare_trials.resolved_threads(), allow_long);
        std::vector<std::string> entries{"compare.md", "compare.csv"};
        for (const auto& s : scenarios) entries.push_back(output_name(s.name) + ".png");
        if (ranks.leader()) folder.emplace(compare_out, entries, force);
      } else {
        for (const auto& s : scenarios) check_before_flying(s);
        check_estimates(scenarios, 0, 1, allow_long);
        const bool several = scenarios.size() > 1;
        std::vector<std::string> entries;
        if (several) {
          for (const auto& s : scenarios) entries.push_back(output_name(s.name));
          entries.push_back("pod_comparison.png");
        } else {
          entries = mission_output_files(scenarios.front());
        }
        const fs::path dir = !out_dir.empty() ? fs::path(out_dir)
                             : several        ? fs::path("out")
                                              : fs::path("out") / output_name(scenarios.front().name);
        if (ranks.leader()) folder.emplace(dir, entries, force);
      }
      return kSuccess;
    });
  int status = agree(setup);
  if (status != kSuccess) return status;
  // The ranks must share one piece of work: the same command line and scenario texts.
  std::string work;
  for (int k = 1; k < argc; ++k) work += std::string(argv[k]) + '\n';
  for (const auto& s : scenarios) work += s.text + '\n';
  if ((status = agree_on_work(work)) != kSuccess || done) return status;

  if (show->parsed()) {
    if (ranks.leader()) std::cout << paper_scenario_text();
    return kSuccess;
  }
  if (evaluate_command->parsed()) return evaluate(flown, trials, folder ? &*folder : nullptr, quiet);
  // Under mpirun only `evaluate` shares its work; every other command runs once, on rank 0.
  if (!ranks.leader()) return kSuccess;
  if (compare_command->parsed()) return compare(scenarios, planners, compare_trials, *folder, quiet);
  return fly(scenarios, *folder, quiet);
}

}  // namespace

int run(int argc, char** argv) { return check_standard_output(run_commands(argc, argv)); }

bool started_by_mpi_launcher() {
  return std::ranges::any_of(kLauncherSizes,
                             [](const char* variable) { return std::getenv(variable) != nullptr; });
}

}  // namespace castaway::cli
