#pragma once
//! What a search will cost, and what this process may spend: castaway refuses work it cannot
//! finish rather than running out of memory halfway or running for weeks.

#include <string>

#include "castaway/scenario/scenario.hpp"

namespace castaway {

//! The memory this process may use: the least of the machine's physical memory, its control
//! group's limit (cgroup v1 or v2, up to the root) and its address-space and data-segment limits
//! (ulimit -v, ulimit -d).
struct MemoryLimit {
  double bytes = 0.0;
  std::string source;  //!< which limit it is, for messages ("the address-space limit (ulimit -v)")
};
[[nodiscard]] MemoryLimit memory_limit();

//! A rough, deliberately generous estimate of a run: its peak memory and its wall time on one core
//! of a machine like the project's (the costs per cell were measured there; docs/performance.md
//! compares the estimate with measured runs).
struct WorkEstimate {
  double scans = 0.0;           //!< scans the mission flies
  double cells = 0.0;           //!< cells of the belief's grid
  double beliefs = 0.0;         //!< beliefs held at once
  double bytes_per_cell = 8.0;  //!< of one belief: its mass, and a share per layer of a layered model
  double belief_bytes = 0.0;    //!< cells × bytes_per_cell × beliefs
  double kernel_bytes = 0.0;    //!< the displacement kernel and its convolution buffers
  double log_bytes = 0.0;       //!< the per-scan log and its JSON summary
  double trial_bytes = 0.0;     //!< Monte Carlo detection times
  double bytes = 0.0;           //!< the sum
  double mission_seconds = 0.0;
  double trial_seconds = 0.0;
  double seconds = 0.0;  //!< the sum
  [[nodiscard]] std::string describe_memory() const;
  [[nodiscard]] std::string describe_time() const;
};

//! The estimate for flying `scenario`, then (when `trials` > 0) evaluating it with that many
//! Monte Carlo trials over `threads` threads.
[[nodiscard]] WorkEstimate estimate_work(const Scenario& scenario, int trials = 0, int threads = 1);

//! Longest estimated run started without being asked to go ahead anyway [s]: a day.
inline constexpr double kLongRunSeconds = 86400.0;
//! Share of the memory limit a run may be estimated to take.
inline constexpr double kMemoryShare = 0.8;

//! Throws ScenarioError (no line, naming grid or mission.duration) when the estimate exceeds
//! kMemoryShare of `limit`, or `max_seconds` (0 = no limit on time).
void check_work(const Scenario& scenario, const WorkEstimate& estimate, const MemoryLimit& limit,
                double max_seconds);

//! "1.3 GB", "512 MB"; "31 hours", "4.2 minutes".
[[nodiscard]] std::string format_bytes(double bytes);
[[nodiscard]] std::string format_duration(double seconds);

}  // namespace castaway
