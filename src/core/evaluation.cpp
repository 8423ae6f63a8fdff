#include "castaway/core/evaluation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>
#include <thread>

#include "checks.hpp"
#include "quadrature.hpp"

namespace castaway {
namespace {

//! SplitMix64: decorrelates the per-trial seeds (seed, i).
std::uint64_t mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

//! z with Φ(z) = p, by bisection.
double normal_quantile(double p) {
  double lo = -10.0, hi = 10.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (detail::normal_cdf(mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::vector<double> cumulative(const std::vector<double>& w) {
  std::vector<double> c(w.size());
  double s = 0.0;
  for (std::size_t k = 0; k < w.size(); ++k) c[k] = (s += w[k]);
  return c;
}

std::size_t draw(const std::vector<double>& cum, std::mt19937_64& rng) {
  const double u = std::uniform_real_distribution<double>(0.0, cum.back())(rng);
  return std::min<std::size_t>(
      static_cast<std::size_t>(std::upper_bound(cum.begin(), cum.end(), u) - cum.begin()), cum.size() - 1);
}

}  // namespace

void TrialOptions::validate() const {
  detail::require_integer_in(trials, "TrialOptions.trials", 1, kMaxTrials);
  if (threads < 0 || threads > kMaxThreads)
    throw ParameterError("TrialOptions.threads", "must be an integer in [0, " + std::to_string(kMaxThreads) +
                                                     "] (0 = every hardware thread) (got " +
                                                     std::to_string(threads) + ")");
  if (!(confidence > 0.0 && confidence < 1.0))
    throw ParameterError("TrialOptions.confidence", "must be in (0, 1)");
  if (partition_count < 1 || partition_index < 0 || partition_index >= partition_count)
    throw std::invalid_argument("partition_index: must be in [0, partition_count)");
}

std::size_t Evaluation::scan_at(double t) const {
  // The last scan at or before t (scan_at_or_before), or the first when t precedes it.
  const auto it = std::upper_bound(time.begin(), time.end(), t + 1e-9 * (1.0 + std::abs(t)));
  return it == time.begin() ? 0 : static_cast<std::size_t>(it - time.begin()) - 1;
}

double Evaluation::largest_z() const {
  double z = 0.0;
  for (std::size_t k = 0; k < time.size(); ++k) {
    const double p = predicted[k];
    if (!(p > 0.0 && p < 1.0)) continue;
    z = std::max(z, std::abs(empirical[k] - p) / std::sqrt(p * (1.0 - p) / trials));
  }
  return z;
}

void summarize(Evaluation& e, const MissionResult& mission, double dt, double confidence) {
  const int steps = static_cast<int>(mission.steps.size());
  e.trials = 0;
  e.detected = 0;
  e.time.clear();
  e.predicted.clear();
  e.empirical.clear();
  e.lower.clear();
  e.upper.clear();
  e.restricted_mttd_predicted = 0.0;
  for (double t : e.detection_time)
    if (t != Evaluation::kTrialNotRun) ++e.trials;
  // Curves.
  std::vector<int> found(steps + 1, 0);
  const double end = steps > 0 ? mission.steps.back().time : 0.0;
  double restricted = 0.0, restricted_sq = 0.0;
  for (double t : e.detection_time) {
    if (t == Evaluation::kTrialNotRun) continue;
    const double capped = t < 0.0 ? end : t;
    restricted += capped;
    restricted_sq += capped * capped;
    if (t < 0.0) continue;
    ++e.detected;
    const int k = static_cast<int>(std::llround(t / dt));
    ++found[std::clamp(k, 0, steps)];
  }
  const double n = std::max(1, e.trials);
  e.restricted_mttd_empirical = restricted / n;
  e.restricted_mttd_standard_error = std::sqrt(
      std::max(0.0, restricted_sq / n - e.restricted_mttd_empirical * e.restricted_mttd_empirical) / n);
  const double z = normal_quantile(0.5 + 0.5 * confidence);
  int cumulative_found = 0;
  for (int k = 1; k <= steps; ++k) {
    cumulative_found += found[k];
    const auto& s = mission.steps[k - 1];
    const double phat = cumulative_found / n;
    // Wilson score interval.
    const double denom = 1.0 + z * z / n;
    const double centre = (phat + z * z / (2.0 * n)) / denom;
    const double half = z * std::sqrt(phat * (1.0 - phat) / n + z * z / (4.0 * n * n)) / denom;
    e.time.push_back(s.time);
    e.predicted.push_back(s.cumulative_pod);
    e.empirical.push_back(phat);
    e.lower.push_back(std::max(0.0, centre - half));
    e.upper.push_back(std::min(1.0, centre + half));
    e.restricted_mttd_predicted += s.time * s.first_detection;
  }
  if (steps > 0) e.restricted_mttd_predicted += std::exp(mission.steps.back().log_no_detection) * end;
}

int TrialOptions::resolved_threads() const {
  const long long wanted =
      threads > 0 ? threads : static_cast<long long>(std::max(1u, std::thread::hardware_concurrency()));
  return static_cast<int>(std::min<long long>(wanted, kMaxThreads));
}

Evaluation evaluate_mission(const SearchProblem& problem, const MissionResult& mission,
                            const TrialOptions& options) {
  options.validate();
  problem.validate();
  const Belief& prior = problem.prior;
  const MotionModel& motion = *problem.motion;
  const double dt = problem.options.dt;
  if (mission.tracks.size() != problem.searchers.size())
    throw std::invalid_argument("evaluate: the mission has " + std::to_string(mission.tracks.size()) +
                                " tracks for a team of " + std::to_string(problem.searchers.size()));
  const auto started = std::chrono::steady_clock::now();
  const Grid g0 = prior.grid();
  const int steps = static_cast<int>(mission.steps.size());
  for (const Track& track : mission.tracks)
    if (track.poses.size() < mission.steps.size() + 1)
      throw std::invalid_argument("evaluate: the track of " + track.searcher + " has " +
                                  std::to_string(track.poses.size()) + " poses for " +
                                  std::to_string(mission.steps.size()) + " scans");

  std::vector<double> weights(prior.cell_mass());
  weights.push_back(prior.outside_mass());  // the last index: off the grid, never detected
  const std::vector<double> cell_cum = cumulative(weights);

  const auto age_steps = prior_age_steps(problem.prior_age, dt);
  const double window = problem.distress_window;

  Evaluation e;
  e.trials = options.trials;
  e.detection_time.assign(options.trials, Evaluation::kTrialNotRun);
  auto run_trial = [&](int t) {
    e.detection_time[t] = -1.0;
    std::mt19937_64 rng(mix(options.seed ^ mix(static_cast<std::uint64_t>(t))));
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    const std::size_t c = draw(cell_cum, rng);
    if (c == g0.cell_count()) return;
    // The true target: anywhere in its cell (the belief spreads a cell's mass over the cell), then
    // moved in continuous space by the motion model's own displacement, never by the grid's kernel;
    // the filter's grid may lose it, the truth does not.
    const int i = static_cast<int>(c % g0.nx), j = static_cast<int>(c / g0.nx);
    SimulatedTarget target;
    target.position = {g0.x_min + (i + uniform(rng)) * g0.cell_size,
                       g0.y_min + (j + uniform(rng)) * g0.cell_size};
    motion.start_target(target, rng);
    // From the datum's time to the search's start, in the steps aged_prior takes; with a distress
    // window, from the object's own start in it (drawn last: window 0 keeps every trial's draws),
    // a step that straddles the start moving only over its part after it.
    if (window > 0.0) {
      const double start = -problem.prior_age + window * uniform(rng);
      for (const auto& [time, step] : age_steps) {
        if (time + step <= start) continue;
        if (time < start) {
          motion.move_target(target, start, time + step - start, rng);
        } else {
          motion.move_target(target, time, step, rng);
        }
      }
    } else {
      for (const auto& [time, step] : age_steps) motion.move_target(target, time, step, rng);
    }
    for (int k = 1; k <= steps; ++k) {
      motion.move_target(target, (k - 1) * dt, dt, rng);
      // Each searcher's scan, independently: the first to detect ends the trial.
      for (std::size_t s = 0; s < problem.searchers.size(); ++s) {
        // Not flying (before its launch, after its endurance): no scan. A track without flags
        // (built by hand) scanned at every step.
        const auto& scanned = mission.tracks[s].scanned;
        if (static_cast<std::size_t>(k) <= scanned.size() && !scanned[static_cast<std::size_t>(k) - 1])
          continue;
        const Pose& p = mission.tracks[s].poses[k];
        const double dx = p.x - target.position[0], dy = p.y - target.position[1];
        if (uniform(rng) < problem.searchers[s].detection->detection_probability_sq(dx * dx + dy * dy)) {
          e.detection_time[t] = mission.steps[k - 1].time;
          return;
        }
      }
    }
  };
  // No more workers than this share has trials, nor than kMaxThreads: a thread costs a stack
  // whether or not it gets a trial.
  const long long share_trials =
      (static_cast<long long>(options.trials) - options.partition_index + options.partition_count - 1) /
      options.partition_count;
  const int threads =
      static_cast<int>(std::max(1LL, std::min<long long>(options.resolved_threads(), share_trials)));
  std::vector<std::thread> pool;
  for (int w = 0; w < threads; ++w)
    pool.emplace_back([&, w] {
      // In 64 bits: threads × partition_count (MPI ranks) may exceed an int.
      const long long stride = static_cast<long long>(threads) * options.partition_count;
      for (long long t = options.partition_index + static_cast<long long>(w) * options.partition_count;
           t < options.trials; t += stride)
        run_trial(static_cast<int>(t));
    });
  for (auto& th : pool) th.join();

  summarize(e, mission, dt, options.confidence);
  e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return e;
}

}  // namespace castaway
