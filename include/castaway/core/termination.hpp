#pragma once
//! When a planner stops searching and returns its best plan so far: one composable condition
//! (after OMPL's PlannerTerminationCondition) instead of checks written out in each planner.

#include <atomic>
#include <chrono>
#include <functional>
#include <vector>

namespace castaway {

struct PlanningBudget;

class Termination {
 public:
  //! Asked with the objective evaluations spent so far.
  using Condition = std::function<bool(int evaluations)>;

  Termination() = default;  //!< never reached
  explicit Termination(Condition condition);

  //! Reached once `max` evaluations are spent; never for max <= 0 ("no limit").
  [[nodiscard]] static Termination after_evaluations(int max);
  //! Reached `max` seconds of wall-clock time after this call; never for max <= 0.
  [[nodiscard]] static Termination after_seconds(double max);
  //! Reached while `*flag` is raised (a signal handler's stop request); never for a null flag.
  [[nodiscard]] static Termination on_request(const std::atomic<bool>* flag);
  //! A planner's budget (evaluations and time, counted from now) or the caller's stop request.
  [[nodiscard]] static Termination of(const PlanningBudget& budget, const std::atomic<bool>* stop);

  //! Reached when either is.
  friend Termination operator||(Termination a, Termination b);

  [[nodiscard]] bool reached(int evaluations) const;
  //! Seconds since this condition was made (the planner's compute time).
  [[nodiscard]] double elapsed() const;

 private:
  std::vector<Condition> any_of_;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

}  // namespace castaway
