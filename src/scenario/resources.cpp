#include "castaway/scenario/resources.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <vector>

#include "castaway/core/filter.hpp"
#include "castaway/core/leeway_drift.hpp"
#include "castaway/core/patterns.hpp"
#include "castaway/core/planner.hpp"
#include "castaway/core/sensor.hpp"

namespace castaway {

namespace {

// Costs on the project's machine (docs/performance.md), rounded up.
constexpr double kFilterSecondsPerCell = 8e-9;      //!< one drifting filter step, per grid cell
constexpr double kDirectSecondsPerWeight = 0.5e-9;  //!< direct convolution, per cell and kernel weight
constexpr double kFftSecondsPerCell = 40e-9;        //!< FFT convolution, per padded cell
//! Scoring or updating one cell of a sensor window: on the vectorised paths (AVX2, AVX-512), and on
//! the generic one (a CPU without AVX2, or CASTAWAY_WINDOW_PATH=generic).
constexpr double kVectorWindowSecondsPerCell = 1.5e-9;
constexpr double kGenericWindowSecondsPerCell = 3.5e-9;
constexpr double kTrialSecondsPerScan = 15e-9;  //!< one Monte Carlo trial, per scan
constexpr double kLogBytesPerScan = 1500.0;     //!< the per-scan log, and its JSON summary
//! Each vehicle's track in the log and its JSON (`vehicles`: pose, command, flag, share): measured
//! 1.2 KB a scan on the 6-hour raft search.
constexpr double kLogBytesPerVehicleScan = 1500.0;
constexpr double kFixedBeliefs = 10.0;  //!< prior, filter, prediction, rollout copies, convolution buffers
constexpr double kProcessBytes = 40e6;  //!< the process itself: code, libraries, figures being drawn
constexpr double kStartSeconds = 0.05;  //!< preparing a mission: tables, kernels, a pattern's sweep width
//! A leeway prediction (LeewayDrift), per grid cell and prediction interval: the fields sampled and
//! interpolated, each branch's move, spread and jibing (measured 280 ns on the AROME example's
//! 160 000 cells, docs/results.md).
constexpr double kLeewaySecondsPerCellInterval = 300e-9;
//! One Monte Carlo trial of a leeway target, per scan: the object moved through the fields, sampled
//! at its position (measured about 600 ns on the AROME example, docs/results.md).
constexpr double kLeewayTrialSecondsPerScan = 700e-9;
//! A planner's rollout of a motion that is not one kernel (a leeway target), per planning cell and
//! step of the horizon: the belief copied and predicted whole (measured 0.95 ns, receding horizon on
//! the AROME example at 100 m cells).
constexpr double kVaryingRolloutSecondsPerCellStep = 1.2e-9;

//! The least of the limits of a control group and its ancestors: cgroup v2's memory.max, v1's
//! memory.limit_in_bytes ("max" and v1's huge "no limit" value are no limit).
double cgroup_limit() {
  double least = std::numeric_limits<double>::infinity();
  std::ifstream self("/proc/self/cgroup");
  std::string line;
  while (std::getline(self, line)) {
    const auto first = line.find(':'), second = line.find(':', first + 1);
    if (first == std::string::npos || second == std::string::npos) continue;
    const std::string controllers = line.substr(first + 1, second - first - 1);
    std::string path = line.substr(second + 1);
    std::string root, file;
    if (controllers.empty()) {
      root = "/sys/fs/cgroup", file = "memory.max";
    } else if (("," + controllers + ",").find(",memory,") != std::string::npos) {
      root = "/sys/fs/cgroup/memory", file = "memory.limit_in_bytes";
    } else {
      continue;
    }
    for (;;) {
      std::ifstream in(root + path + (path.ends_with('/') ? "" : "/") + file);
      std::string value;
      if (in >> value && value != "max") {
        const double bytes = std::strtod(value.c_str(), nullptr);
        if (bytes > 0.0 && bytes < 1e18) least = std::min(least, bytes);
      }
      if (path.empty() || path == "/") break;
      const auto slash = path.rfind('/');
      path = slash == 0 || slash == std::string::npos ? "/" : path.substr(0, slash);
    }
  }
  return least;
}

double resource_limit(int resource) {
  rlimit limit{};
  if (::getrlimit(resource, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY)
    return std::numeric_limits<double>::infinity();
  return static_cast<double>(limit.rlim_cur);
}

std::string number_text(double value, int significant) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*g", significant, value);
  return text;
}

//! Cells of the grid whose centres a sensor window of `radius` covers, at least one.
double window_cells(double radius, const Grid& grid) {
  const double r = radius / grid.cell_size;
  return std::clamp(std::numbers::pi * r * r + 4.0 * r + 1.0, 1.0, static_cast<double>(grid.cell_count()));
}

}  // namespace

MemoryLimit memory_limit() {
  const double physical =
      static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGE_SIZE));
  MemoryLimit limit{physical > 0.0 ? physical : std::numeric_limits<double>::infinity(),
                    "this machine's memory"};
  const auto lower = [&](double bytes, const char* source) {
    if (bytes < limit.bytes) limit = {bytes, source};
  };
  lower(cgroup_limit(), "the memory limit of this process's control group");
  lower(resource_limit(RLIMIT_AS), "this process's address-space limit (ulimit -v)");
  lower(resource_limit(RLIMIT_DATA), "this process's data-segment limit (ulimit -d)");
  return limit;
}

std::string format_bytes(double bytes) {
  if (bytes >= 1e9) return number_text(bytes / 1e9, 3) + " GB";
  if (bytes >= 1e6) return number_text(bytes / 1e6, 3) + " MB";
  return number_text(bytes / 1e3, 3) + " kB";
}

std::string format_duration(double seconds) {
  if (seconds >= 2.0 * 86400.0) return number_text(seconds / 86400.0, 3) + " days";
  if (seconds >= 2.0 * 3600.0) return number_text(seconds / 3600.0, 3) + " hours";
  if (seconds >= 120.0) return number_text(seconds / 60.0, 3) + " minutes";
  return number_text(seconds, 3) + " s";
}

std::string WorkEstimate::describe_memory() const {
  std::string text = "about " + format_bytes(bytes) + " (" + number_text(cells, 6) + " cells × " +
                     number_text(bytes_per_cell, 3) + " bytes × " + number_text(beliefs, 6) +
                     " beliefs held at once";
  if (kernel_bytes > 0.01 * bytes) text += ", " + format_bytes(kernel_bytes) + " for the drift kernel";
  if (log_bytes > 0.01 * bytes)
    text += ", " + format_bytes(log_bytes) + " for the log of " + number_text(scans, 6) + " scans";
  if (trial_bytes > 0.01 * bytes) text += ", " + format_bytes(trial_bytes) + " for the trials";
  return text + ")";
}

std::string WorkEstimate::describe_time() const {
  std::string text = "about " + format_duration(seconds) + " (" + number_text(scans, 6) + " scans of a " +
                     number_text(cells, 6) + "-cell belief";
  if (trial_seconds > 0.01 * seconds)
    text += ", then " + format_duration(trial_seconds) + " of Monte Carlo trials";
  return text + ")";
}

WorkEstimate estimate_work(const Scenario& s, int trials, int threads) {
  const double window_seconds_per_cell =  // [s]
      window_path() == WindowPath::generic ? kGenericWindowSecondsPerCell : kVectorWindowSecondsPerCell;
  WorkEstimate e;
  const Grid& g = s.grid;
  e.cells = static_cast<double>(g.cell_count());
  e.scans = std::max(1.0, std::round(s.duration / s.dt));
  // The snapshots kept: the snapshot times and those the geographic outputs add (run_scenario).
  std::vector<long long> kept;
  for (const double t : s.snapshot_times) kept.push_back(scan_at_or_before(t, s.dt));
  for (const double t : output_times(s)) kept.push_back(scan_at_or_before(t, s.dt));
  std::sort(kept.begin(), kept.end());
  kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
  e.beliefs = kFixedBeliefs + static_cast<double>(kept.size());
  const bool moving = !s.motion.is_stationary();

  // The filter's update, and its prediction with the kernel the prediction will use.
  // Each vehicle scans its own window; the planner's estimate uses the team's mean window, times
  // the vehicles (a team's choice scores each vehicle's candidates).
  const std::vector<VehicleSpec> team = team_of(s);
  const double vehicles = static_cast<double>(team.size());
  double windows = 0.0, max_turn_rate = 0.0;
  for (const auto& v : team) {
    const SensorSpec& spec = sensor_of(s, v);
    windows += window_cells(DetectionTable(*spec.model.make(), spec.threshold).window_radius(), g);
    max_turn_rate = std::max(max_turn_rate, v.vehicle.max_turn_rate);
  }
  const double window = windows / vehicles;
  double filter_seconds = windows * window_seconds_per_cell;
  // A decentralised team keeps a belief per vehicle, each filtered again over the links' latency.
  const double own_filters =
      s.team.planning == TeamPlanning::centralised
          ? 0.0
          : vehicles * (1.0 + (s.team.planning == TeamPlanning::decentralised ? s.team.comms.latency : 0));
  e.beliefs += 2.0 * (s.team.planning == TeamPlanning::centralised ? 0.0 : vehicles);
  double predict_seconds = 0.0;  // one step's prediction (the prior's age is predicted a step at a time)
  const auto* leeway = std::get_if<LeewaySpec>(&s.motion.model);
  if (leeway) {
    // Not one kernel (Transition::uniform_kernel() is null): the grid is moved once per prediction
    // interval, and each belief holds a share per layer besides its masses.
    e.bytes_per_cell = 8.0 * (1.0 + LeewayDrift::kLayers);
    // Every scan the filter's prediction is a copy of the belief, moved only at the scans that hold
    // an interval's midpoint.
    filter_seconds += e.cells * kFilterSecondsPerCell;
    predict_seconds = e.cells * kLeewaySecondsPerCellInterval * s.dt / leeway->prediction_interval;
    filter_seconds += predict_seconds;
  } else if (moving) {
    const auto motion = make_motion(s);
    const Transition step = motion->transition(g, 0.0, s.dt);
    if (const DisplacementKernel* kernel = step.uniform_kernel()) {
      const double weights = static_cast<double>(kernel->weights().size());
      const double padded = (g.nx + 2.0 * kernel->radius_x()) * (g.ny + 2.0 * kernel->radius_y());
      double prediction = e.cells * kFilterSecondsPerCell;
      const ConvolutionMethod method = s.motion.convolution == ConvolutionMethod::automatic
                                           ? Convolver::choose(*kernel)
                                           : s.motion.convolution;
      if (method == ConvolutionMethod::direct)
        prediction += e.cells * weights * kDirectSecondsPerWeight;
      else if (method == ConvolutionMethod::separable)
        prediction += e.cells * (kernel->width() + kernel->height()) * kDirectSecondsPerWeight;
      else
        prediction += padded * kFftSecondsPerCell;
      // One prediction a block (the n-step kernel costs about what the step's does: the rule keeps
      // its move under half a cell); the prior's age is predicted a step at a time.
      filter_seconds += prediction / SearchFilter::scans_per_prediction(step, g.cell_size, s.filter);
      predict_seconds = prediction;
      e.kernel_bytes = 8.0 * weights * 4.0 + (method == ConvolutionMethod::fft ? 3.0 * 16.0 * padded : 0.0);
    }
  }

  // Planning: the planner's own estimate of the windows it scores and the beliefs it keeps.
  const PlanningWork work = make_planner(s)->work({window, moving, max_turn_rate});
  e.beliefs += work.beliefs;
  // A decentralised team whose every vehicle plans the whole team plans it once per vehicle.
  const double plans_per_scan =
      s.team.planning == TeamPlanning::decentralised && s.team.comms.plans == PlanKnowledge::joint ? vehicles
                                                                                                   : 1.0;
  double planning_seconds =
      plans_per_scan * vehicles *
      std::min(work.window_cells_per_scan * window_seconds_per_cell, work.max_seconds_per_scan);
  // A motion that is not one kernel has no incremental rollout: each of a plan's rollouts copies
  // and predicts the whole planning grid at every step of its horizon.
  if (const auto* pc = std::get_if<PiecewiseConstantOptions>(&s.planner.options); pc && leeway) {
    const double evaluations = pc->budget.max_evaluations > 0
                                   ? pc->budget.max_evaluations
                                   : PiecewiseConstantOptions::kUnlimitedEvaluations;
    const double horizon = pc->horizon_steps();
    const double period = pc->replan_period > 0 ? pc->replan_period : horizon;
    const double f = pc->planning_cell_factor;
    double rollouts =
        evaluations * horizon * std::max(1.0, e.cells / (f * f)) * kVaryingRolloutSecondsPerCellStep / period;
    if (pc->budget.max_seconds > 0.0) rollouts = std::min(rollouts, pc->budget.max_seconds / period);
    planning_seconds += plans_per_scan * rollouts;
  }
  e.mission_seconds = kStartSeconds + e.scans * (filter_seconds * (1.0 + own_filters) + planning_seconds);
  // The prior predicted over its age (prior.time before mission.start_time), a step of dt at a time.
  if (s.prior_age > 0.0) e.mission_seconds += std::ceil(s.prior_age / s.dt) * predict_seconds;
  e.log_bytes = e.scans * (kLogBytesPerScan + vehicles * kLogBytesPerVehicleScan);
  if (trials > 0) {
    e.trial_bytes = 16.0 * trials;
    // A leeway object is moved through its fields from the prior's time, the age included.
    const double trial_scans = leeway ? e.scans + std::ceil(s.prior_age / s.dt) : e.scans;
    e.trial_seconds = trials * trial_scans * (leeway ? kLeewayTrialSecondsPerScan : kTrialSecondsPerScan) /
                      std::max(1, threads);
  }
  e.belief_bytes = e.bytes_per_cell * e.cells * e.beliefs;
  e.bytes = kProcessBytes + e.belief_bytes + e.kernel_bytes + e.log_bytes + e.trial_bytes;
  e.seconds = e.mission_seconds + e.trial_seconds;
  return e;
}

void check_work(const Scenario& s, const WorkEstimate& e, const MemoryLimit& limit, double max_seconds) {
  if (e.bytes > kMemoryShare * limit.bytes) {
    const bool log = e.log_bytes > e.belief_bytes + e.kernel_bytes;
    throw ScenarioError(s.source, 0, log ? "mission.duration" : "grid",
                        "this search needs " + e.describe_memory() + ", more than " +
                            number_text(100.0 * kMemoryShare, 2) + " % of " + limit.source + ", " +
                            format_bytes(limit.bytes) +
                            (log ? ": shorten the mission or lengthen the scan period"
                                 : ": use larger cells or a smaller area"));
  }
  if (max_seconds > 0.0 && e.seconds > max_seconds) {
    throw ScenarioError(s.source, 0, "mission.duration",
                        "this search would take " + e.describe_time() +
                            " on a machine like castaway's test "
                            "machine, more than " +
                            format_duration(max_seconds) +
                            ": shorten it, use larger cells, or pass --allow-long-run to start it anyway");
  }
}

}  // namespace castaway
