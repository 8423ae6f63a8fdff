#include "castaway/core/termination.hpp"

#include <algorithm>
#include <utility>

#include "castaway/core/planner.hpp"

namespace castaway {

Termination::Termination(Condition condition) {
  if (condition) any_of_.push_back(std::move(condition));
}

Termination Termination::after_evaluations(int max) {
  if (max <= 0) return {};
  return Termination([max](int evaluations) { return evaluations >= max; });
}

Termination Termination::after_seconds(double max) {
  if (!(max > 0.0)) return {};
  const auto start = std::chrono::steady_clock::now();
  return Termination([start, max](int) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= max;
  });
}

Termination Termination::on_request(const std::atomic<bool>* flag) {
  if (flag == nullptr) return {};
  return Termination([flag](int) { return flag->load(std::memory_order_relaxed); });
}

Termination Termination::of(const PlanningBudget& budget, const std::atomic<bool>* stop) {
  return on_request(stop) || after_evaluations(budget.max_evaluations) || after_seconds(budget.max_seconds);
}

Termination operator||(Termination a, Termination b) {
  for (auto& c : b.any_of_) a.any_of_.push_back(std::move(c));
  a.started_ = std::min(a.started_, b.started_);
  return a;
}

bool Termination::reached(int evaluations) const {
  for (const auto& c : any_of_)
    if (c(evaluations)) return true;
  return false;
}

double Termination::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

}  // namespace castaway
