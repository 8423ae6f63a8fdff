// The planners as Python objects, and planners written in Python: a subclass of castaway.Planner
// plans inside the C++ mission, given a PlanningProblem that is valid during its plan() call.
#include <pybind11/stl.h>

#include <chrono>
#include <initializer_list>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "castaway/core/objective.hpp"
#include "castaway/core/patterns.hpp"
#include "castaway/core/planner.hpp"
#include "module.hpp"

namespace castaway::python {
namespace {

//! The value of enum E whose to_string() is `name`; ValueError naming `what` and the choices.
template <class E>
E parse_choice(const std::string& what, const std::string& name, std::initializer_list<E> values) {
  std::string choices;
  for (E v : values) {
    if (to_string(v) == name) return v;
    if (!choices.empty()) choices += ", ";
    choices += to_string(v);
  }
  throw py::value_error(what + ": '" + name + "' is not one of " + choices);
}

//! What a Python planner is given: the PlanningProblem of one plan() call, valid during it only
//! (it refers to the mission's belief, which changes after the call).
struct PlanningView {
  const PlanningProblem* problem = nullptr;
  RolloutWorkspace workspace;
  [[nodiscard]] const PlanningProblem& get() const {
    if (problem == nullptr)
      throw std::runtime_error("castaway.PlanningProblem: valid only during the plan() call it was given to");
    return *problem;
  }
};

//! Searcher `s` of the problem's team; IndexError for another.
const SearcherState& searcher_of(const PlanningView& v, std::size_t s) {
  const auto& team = v.get().team;
  if (s >= team.size())
    throw py::index_error("PlanningProblem: searcher " + std::to_string(s) + " of a team of " +
                          std::to_string(team.size()));
  return team[s];
}

//! Turn rates given by Python: one sequence per searcher or, for a team of one, one sequence.
//! ValueError, its message `what` then the count, for another number of sequences.
std::vector<std::vector<double>> controls_from(const py::handle& value, std::size_t team,
                                               const std::string& what) {
  std::vector<std::vector<double>> controls;
  const auto items = value.cast<py::sequence>();
  if (items.size() > 0 && !py::isinstance<py::sequence>(items[0])) {
    controls.push_back(value.cast<std::vector<double>>());
  } else {
    controls = value.cast<std::vector<std::vector<double>>>();
  }
  if (controls.size() != team)
    throw py::value_error(what + std::to_string(controls.size()) + " control sequences for a team of " +
                          std::to_string(team));
  return controls;
}

//! A plan returned by Python: a castaway.Plan, or its turn rates (controls_from).
Plan plan_from(const py::handle& value, std::size_t team) {
  if (py::isinstance<Plan>(value)) return value.cast<Plan>();
  Plan plan;
  plan.controls = controls_from(value, team, "plan(): returned ");
  return plan;
}

//! A planner written in Python: its plan(problem) runs with the GIL, inside the C++ mission.
class PyPlanner final : public Planner {
 public:
  [[nodiscard]] Plan plan(const PlanningProblem& problem) override {
    const auto started = std::chrono::steady_clock::now();
    py::gil_scoped_acquire gil;
    const py::function f = py::get_override(static_cast<const Planner*>(this), "plan");
    if (!f) throw std::logic_error("a castaway.Planner written in Python must define plan(problem)");
    auto planning = std::make_shared<PlanningView>();
    planning->problem = &problem;
    struct Expire {
      PlanningView& view;
      ~Expire() { view.problem = nullptr; }
    } expire{*planning};
    Plan plan = plan_from(f(planning), problem.team.size());
    for (const auto& c : plan.controls)
      if (c.empty()) throw py::value_error("plan(): returned an empty control sequence");
    plan.compute_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return plan;
  }
  void reset() override {
    py::gil_scoped_acquire gil;
    if (const py::function f = py::get_override(static_cast<const Planner*>(this), "reset")) f();
  }
  [[nodiscard]] int replan_period() const override {
    py::gil_scoped_acquire gil;
    if (const py::function f = py::get_override(static_cast<const Planner*>(this), "replan_period")) {
      const int period = f().cast<int>();
      if (period < 1) throw py::value_error("replan_period(): must be >= 1");
      return period;
    }
    return 1;
  }
  [[nodiscard]] std::string name() const override {
    py::gil_scoped_acquire gil;
    if (const py::function f = py::get_override(static_cast<const Planner*>(this), "name"))
      return f().cast<std::string>();
    return py::type::of(py::cast(this)).attr("__name__").cast<std::string>();
  }
};

}  // namespace

void bind_planners(py::module_& m) {
  py::class_<Plan>(m, "Plan", "A plan: one sequence of turn rates [rad/s] per searcher, one per step.")
      .def(py::init([](std::vector<std::vector<double>> controls, double utility) {
             Plan p;
             p.controls = std::move(controls);
             p.utility = utility;
             return p;
           }),
           py::arg("controls"), py::arg("utility") = 0.0)
      .def_readonly("controls", &Plan::controls, "Per searcher, the commands of each step [rad/s].")
      .def_readonly("utility", &Plan::utility, "The objective of the plan, relative to the current Q_k.")
      .def_readonly("evaluations", &Plan::evaluations, "Objective rollouts spent.")
      .def_readonly("compute_seconds", &Plan::compute_seconds, "Wall time of the plan [s].")
      .def_property_readonly(
          "status", [](const Plan& p) { return to_string(p.status); }, "'converged' or 'budget_exhausted'.");

  py::class_<PlanningView, std::shared_ptr<PlanningView>>(
      m, "PlanningProblem",
      "What a planner written in Python is given: valid during its plan() call only (afterwards every\n"
      "attribute raises RuntimeError). Beliefs are copies, normalised to the current undetected mass.")
      .def_property_readonly(
          "belief", [](const PlanningView& v) { return v.get().belief; },
          "The posterior after the latest scan (a copy, unnormalised: masses relative to one another).")
      .def_property_readonly(
          "predicted",
          [](const PlanningView& v) -> py::object {
            const auto& p = v.get();
            if (p.predicted == nullptr) return py::none();
            return py::cast(*p.predicted);
          },
          "The belief predicted over the next step (a copy), or None.")
      .def_property_readonly(
          "time", [](const PlanningView& v) { return v.get().time; }, "Of the belief [s].")
      .def_property_readonly(
          "dt", [](const PlanningView& v) { return v.get().dt; }, "Scan period [s].")
      .def_property_readonly(
          "steps_remaining", [](const PlanningView& v) { return v.get().steps_remaining; }, "Scans left.")
      .def_property_readonly(
          "separation", [](const PlanningView& v) { return v.get().separation; },
          "Least distance to keep between searchers [m] (0: none).")
      .def_property_readonly("team_size", [](const PlanningView& v) { return v.get().team.size(); })
      .def(
          "pose", [](const PlanningView& v, std::size_t s) { return searcher_of(v, s).pose; },
          py::arg("searcher") = 0, "Where searcher `searcher` is now.")
      .def(
          "vehicle", [](const PlanningView& v, std::size_t s) { return searcher_of(v, s).vehicle; },
          py::arg("searcher") = 0, "Its Vehicle (speed, max_turn_rate).")
      .def(
          "previous_plan",
          [](const PlanningView& v, std::size_t s) { return searcher_of(v, s).previous_plan; },
          py::arg("searcher") = 0, "Its commands of the previous plan not yet flown (may be empty).")
      .def(
          "detection",
          [](const PlanningView& v, std::size_t s) {
            return std::make_shared<DetectionTable>(searcher_of(v, s).detection);
          },
          py::arg("searcher") = 0, "Its sensor's DetectionTable (a copy).")
      .def(
          "flies",
          [](const PlanningView& v, std::size_t s, double time) {
            return searcher_of(v, s).flies(time, v.get().dt);
          },
          py::arg("searcher"), py::arg("time"), "Whether it flies the step from `time` [s].")
      .def(
          "rollout",
          [](PlanningView& v, const py::object& controls) {
            const PlanningProblem& p = v.get();
            const auto sequences = controls_from(controls, p.team.size(), "rollout: ");
            std::vector<RolloutSearcher> team;
            for (const auto& s : p.team)
              team.push_back({&s.detection, s.vehicle.speed, s.pose, s.launch_time, s.endurance});
            std::vector<std::span<const double>> spans(sequences.begin(), sequences.end());
            RolloutOutcome outcome;
            {
              py::gil_scoped_release release;
              outcome = rollout(p.belief, p.motion, team, spans, p.time, p.dt, v.workspace);
            }
            return py::make_tuple(outcome.detection_probability, outcome.expected_undetected_time);
          },
          py::arg("controls"),
          "Flies `controls` (one sequence of turn rates [rad/s] per searcher, or one sequence for a team\n"
          "of one) from the current belief, exactly as the filter would, and returns (P, T): the\n"
          "probability of detection within them, Σ p_i, and E[min(T, N dt)] [s], both relative to the\n"
          "current Q_k (Eq. (11)). Turn rates are not clamped here: keep them within max_turn_rate.")
      .def_property_readonly(
          "stop_requested", [](const PlanningView& v) { return v.get().stop_requested(); },
          "Whether the mission asks for the best plan so far at once.");

  py::class_<Planner, PyPlanner, std::shared_ptr<Planner>>(
      m, "Planner",
      "A planner. Subclass it in Python (call super().__init__()) and define plan(problem) returning a\n"
      "castaway.Plan or one sequence of turn rates [rad/s] per searcher (one sequence for a team of one);\n"
      "optionally replan_period() (commands flown before the next plan, default 1), reset() (forget\n"
      "every mission so far) and name(). It plans inside the C++ mission, with the GIL.")
      .def(py::init<>())
      .def("reset", &Planner::reset, "Forgets every mission so far.")
      .def("replan_period", &Planner::replan_period, "Commands flown before the planner is asked again.")
      .def("name", &Planner::name);

  py::class_<GreedyPlanner, Planner, std::shared_ptr<GreedyPlanner>>(
      m, "GreedyPlanner", "One-step lookahead, Sect. 3.2: the turn rate that minimises q_{k+1}.")
      .def(py::init([](int coarse_samples, double turn_rate_tolerance, double planning_threshold,
                       const std::string& team, int max_evaluations, double max_seconds) {
             GreedyOptions o;
             o.coarse_samples = coarse_samples;
             o.turn_rate_tolerance = turn_rate_tolerance;
             o.planning_threshold = planning_threshold;
             o.team = parse_choice("GreedyPlanner.team", team,
                                   {TeamChoice::joint, TeamChoice::sequential, TeamChoice::uncoordinated});
             o.budget = {max_evaluations, max_seconds};
             o.validate();
             return std::make_shared<GreedyPlanner>(o);
           }),
           py::arg("coarse_samples") = GreedyOptions{}.coarse_samples,
           py::arg("turn_rate_tolerance") = GreedyOptions{}.turn_rate_tolerance,
           py::arg("planning_threshold") = GreedyOptions{}.planning_threshold, py::arg("team") = "joint",
           py::arg("max_evaluations") = 0, py::arg("max_seconds") = 0.0,
           "coarse_samples turn rates in [−u_max, u_max], refined by golden section to turn_rate_tolerance\n"
           "[rad/s]; candidates scored neglecting the likelihood below planning_threshold; a team's choice\n"
           "'joint', 'sequential' or 'uncoordinated'; a budget per plan (0: none).");

  py::class_<PiecewiseConstantPlanner, Planner, std::shared_ptr<PiecewiseConstantPlanner>>(
      m, "PiecewiseConstantPlanner",
      "Piecewise-constant control, Sect. 3.1: `parameters` turn rates each held steps_per_parameter\n"
      "steps, maximising J_P or J_T (Eq. (11)); receding horizon with replan_period > 0.")
      .def(py::init([](int parameters, int steps_per_parameter, const std::string& objective,
                       int replan_period, int max_evaluations, int restarts, std::uint64_t seed,
                       const std::string& global, const std::string& local, int threads) {
             PiecewiseConstantOptions o;
             o.parameters = parameters;
             o.steps_per_parameter = steps_per_parameter;
             o.objective =
                 parse_choice("PiecewiseConstantPlanner.objective", objective,
                              {Objective::detection_probability, Objective::mean_time_to_detection});
             o.replan_period = replan_period;
             o.budget.max_evaluations = max_evaluations;
             o.restarts = restarts;
             o.seed = seed;
             o.global =
                 parse_choice("PiecewiseConstantPlanner.global", global,
                              {GlobalOptimizer::cross_entropy, GlobalOptimizer::crs2, GlobalOptimizer::none});
             o.local = parse_choice("PiecewiseConstantPlanner.local", local,
                                    {LocalOptimizer::gradient, LocalOptimizer::bobyqa});
             o.threads = threads;
             o.validate();
             return std::make_shared<PiecewiseConstantPlanner>(o);
           }),
           py::arg("parameters") = PiecewiseConstantOptions{}.parameters,
           py::arg("steps_per_parameter") = PiecewiseConstantOptions{}.steps_per_parameter,
           py::arg("objective") = "detection_probability", py::arg("replan_period") = 0,
           py::arg("max_evaluations") = PiecewiseConstantOptions{}.budget.max_evaluations,
           py::arg("restarts") = PiecewiseConstantOptions{}.restarts, py::arg("seed") = 1,
           py::arg("global_optimizer") = "cross_entropy", py::arg("local_optimizer") = "gradient",
           py::arg("threads") = 0,
           "objective 'detection_probability' (J_P) or 'mean_time_to_detection' (J_T); replan_period 0\n"
           "flies the whole horizon (open loop); max_evaluations rollouts per plan; global optimizer\n"
           "'cross_entropy', 'crs2' or 'none'; local 'gradient' or 'bobyqa'; threads 0: every core.");

  py::class_<PatternPlanner, Planner, std::shared_ptr<PatternPlanner>>(
      m, "PatternPlanner", "A standard search pattern (IAMSAR) flown by waypoint following.")
      .def(py::init([](const std::string& pattern, std::array<double, 2> datum, double orientation,
                       double track_spacing, double sector_radius, std::array<double, 2> half_extent,
                       bool follow_drift) {
             PatternOptions o;
             o.pattern = parse_choice(
                 "PatternPlanner.pattern", pattern,
                 {Pattern::expanding_square, Pattern::sector, Pattern::parallel_track, Pattern::lawnmower});
             o.datum = datum;
             o.orientation = orientation;
             o.track_spacing = track_spacing;
             o.sector_radius = sector_radius;
             o.half_extent = half_extent;
             o.follow_drift = follow_drift;
             o.validate();
             return std::make_shared<PatternPlanner>(o);
           }),
           py::arg("pattern"), py::arg("datum") = std::array<double, 2>{0.0, 0.0},
           py::arg("orientation") = 0.0, py::arg("track_spacing") = 0.0, py::arg("sector_radius") = 0.0,
           py::arg("half_extent") = PatternOptions{}.half_extent, py::arg("follow_drift") = true,
           "'expanding_square', 'sector', 'parallel_track' or 'lawnmower' about `datum` (x, y) [m], the "
           "first\n"
           "leg along `orientation` [rad, counter-clockwise from east], tracks track_spacing apart [m]\n"
           "(0: the sweep width).");

  py::class_<RandomWalkPlanner, Planner, std::shared_ptr<RandomWalkPlanner>>(
      m, "RandomWalkPlanner", "A baseline: random turn rates, each held `hold` steps.")
      .def(py::init<std::uint64_t, int>(), py::arg("seed") = 1, py::arg("hold") = 10);
}

}  // namespace castaway::python
