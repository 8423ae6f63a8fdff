// Scenarios, search problems and missions (flown whole, or step by step), their results,
// evaluation and comparison, and the files the team loads. Arrays of a result are NumPy views of
// the C++ data, not copies; each keeps the result it belongs to alive. Long calls release the GIL.
#include <pybind11/functional.h>
#include <pybind11/stl.h>
#include <signal.h>

#include <atomic>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "castaway/core/evaluation.hpp"
#include "castaway/report/geo_outputs.hpp"
#include "castaway/report/output.hpp"
#include "castaway/report/report.hpp"
#include "castaway/report/routes.hpp"
#include "castaway/scenario/compare.hpp"
#include "castaway/scenario/scenario.hpp"
#include "module.hpp"

namespace castaway::python {
namespace {

using Result = std::shared_ptr<MissionResult>;
static_assert(sizeof(Pose) == 3 * sizeof(double), "positions() views a Pose as three doubles");

//! One field of the mission's per-scan records, as an array over the scans.
py::array_t<double> step_field(const py::object& self, double StepRecord::*field) {
  const auto& r = self.cast<const MissionResult&>();
  if (r.steps.empty()) return py::array_t<double>(0);
  return view<double>({static_cast<py::ssize_t>(r.steps.size())}, {sizeof(StepRecord)},
                      &(r.steps.front().*field), self);
}

//! A request to stop a mission, from any thread: the mission and its planners read it between
//! scans and evaluations.
struct StopRequest {
  std::atomic<bool> requested{false};
};

//! The stop flag of the mission that owns SIGINT (one at a time: the first run on the main thread).
std::atomic<std::atomic<bool>*> sigint_stop{nullptr};
std::atomic<bool> sigint_seen{false};

extern "C" void on_sigint(int) {
  sigint_seen = true;
  if (std::atomic<bool>* stop = sigint_stop.load()) stop->store(true);
}

//! While a mission flies on the main thread, SIGINT (Ctrl-C) raises its stop flag, as in the
//! command line: the mission and its planners stop within a scan or an evaluation. Python's own
//! handler comes back afterwards.
class SigintGuard {
 public:
  explicit SigintGuard(std::atomic<bool>& stop) {
    const py::module_ threading = py::module_::import("threading");
    if (!threading.attr("current_thread")().is(threading.attr("main_thread")())) return;
    std::atomic<bool>* none = nullptr;
    if (!sigint_stop.compare_exchange_strong(none, &stop)) return;
    sigint_seen = false;
    struct sigaction action {};
    action.sa_handler = on_sigint;
    sigemptyset(&action.sa_mask);
    owner_ = sigaction(SIGINT, &action, &previous_) == 0;
    if (!owner_) sigint_stop = nullptr;
  }
  ~SigintGuard() {
    if (!owner_) return;
    sigaction(SIGINT, &previous_, nullptr);
    sigint_stop = nullptr;
  }
  SigintGuard(const SigintGuard&) = delete;
  SigintGuard& operator=(const SigintGuard&) = delete;
  [[nodiscard]] bool interrupted() const { return owner_ && sigint_seen; }

 private:
  bool owner_ = false;
  struct sigaction previous_ {};
};

using Hook = std::function<void(const MissionProgress&)>;

//! Flies a mission (`fly(hook, stop)`) without the GIL, calling `progress` (if given) with the GIL
//! after every scan. Ctrl-C stops the mission, which returns what it flew so far, and raises
//! KeyboardInterrupt with that partial result as its `result` attribute; an exception raised by
//! `progress` stops it too, and propagates; `request`, set from another thread, stops it and the
//! partial result is returned.
template <class Fly>
Result fly_watched(Fly&& fly, const std::function<void(int, int, double)>& progress,
                   const std::shared_ptr<StopRequest>& request) {
  std::atomic<bool> own{false};
  std::atomic<bool>& stop = request ? request->requested : own;
  std::unique_ptr<py::error_already_set> failure;
  const Hook hook = [&](const MissionProgress& p) {
    if (!progress || stop) return;
    py::gil_scoped_acquire gil;
    try {
      progress(p.step, p.total_steps, p.cumulative_pod);
    } catch (py::error_already_set& e) {
      failure = std::make_unique<py::error_already_set>(std::move(e));
      stop = true;
    }
  };
  auto result = std::make_shared<MissionResult>();
  bool interrupted = false;
  {
    const SigintGuard sigint(stop);
    py::gil_scoped_release release;
    *result = fly(hook, &stop);
    interrupted = sigint.interrupted();
  }
  if (failure) throw std::move(*failure);
  if (interrupted) {
    py::object error = py::module_::import("builtins")
                           .attr("KeyboardInterrupt")(
                               "castaway: the mission was stopped by Ctrl-C; the partial result is this "
                               "exception's `result`");
    error.attr("result") = py::cast(result);
    PyErr_SetObject(PyExc_KeyboardInterrupt, error.ptr());
    throw py::error_already_set();
  }
  return result;
}

//! A scenario ready to fly (castaway.prepare): its search problem and planner.
struct Prepared {
  SearchProblem problem;
  std::shared_ptr<Planner> planner;
};

}  // namespace

void bind_missions(py::module_& m) {
  py::class_<Scenario>(m, "Scenario", "A validated search scenario (docs/scenario.md).")
      .def_readonly("name", &Scenario::name, "The scenario's name (a label).")
      .def_readonly("description", &Scenario::description)
      .def_readonly("source", &Scenario::source, "The file it was read from, or the label given.")
      .def_readonly("text", &Scenario::text, "The YAML text as read.")
      .def_readonly("duration", &Scenario::duration, "Search time [s].")
      .def_readonly("dt", &Scenario::dt, "Scan period [s].")
      .def_readonly("report_times", &Scenario::report_times, "Times P is reported at [s].")
      .def_readonly("snapshot_times", &Scenario::snapshot_times, "Times the belief is kept at [s].")
      .def_property_readonly(
          "origin",
          [](const Scenario& s) -> py::object {
            if (!s.origin) return py::none();
            return py::make_tuple(s.origin->latitude, s.origin->longitude);
          },
          "(latitude, longitude) [deg] of the local frame's origin, or None for a search without positions\n"
          "on the Earth: castaway.LocalFrame(*scenario.origin) maps the search's metres to the Earth.")
      .def("__repr__", [](const Scenario& s) {
        return "<castaway.Scenario '" + s.name + "': " + std::to_string(s.duration) + " s>";
      });

  m.def("load_scenario", &load_scenario_file, py::arg("path"),
        "Reads and validates a scenario YAML file (docs/scenario.md). Raises ScenarioError naming\n"
        "the file, line and key of what is wrong, or OSError-like ScenarioError for a file that\n"
        "cannot be read.");
  m.def("parse_scenario", &parse_scenario, py::arg("text"), py::arg("source") = "<string>",
        "Validates a scenario given as YAML text; `source` labels it in messages.");
  m.def("paper_scenario", &paper_scenario,
        "The paper's stationary-target search: greedy, 300 s (examples/paper-static-greedy.yaml).");

  py::class_<MissionResult, Result>(m, "MissionResult",
                                    "What a mission flew and found. Its arrays are read-only views of the "
                                    "result's own data: they keep it alive, and cost no copy.")
      .def_property_readonly(
          "times", [](const py::object& self) { return step_field(self, &StepRecord::time); },
          "Time of each scan k = 1..K [s].")
      .def_property_readonly(
          "cumulative_pod",
          [](const py::object& self) { return step_field(self, &StepRecord::cumulative_pod); },
          "P_k = 1 − Q_k after each scan (Eq. 7): the probability that the target was found by then.")
      .def_property_readonly(
          "first_detection",
          [](const py::object& self) { return step_field(self, &StepRecord::first_detection); },
          "p_k: the probability of first detection at scan k (Eq. 8).")
      .def_property_readonly(
          "no_detection", [](const py::object& self) { return step_field(self, &StepRecord::no_detection); },
          "q_k: the probability of no detection at scan k given none before (Eq. 5).")
      .def_readonly("interrupted", &MissionResult::interrupted, "Stopped before the planned duration.")
      .def_readonly("plans", &MissionResult::plans, "Plans made.")
      .def_readonly("evaluations", &MissionResult::evaluations, "The planners' objective evaluations.")
      .def_readonly("wall_seconds", &MissionResult::wall_seconds, "The mission's wall time [s].")
      .def_readonly("planning_seconds", &MissionResult::planning_seconds, "Time spent planning [s].")
      .def_property_readonly(
          "searchers",
          [](const MissionResult& r) {
            std::vector<std::string> names;
            for (const auto& t : r.tracks) names.push_back(t.searcher);
            return names;
          },
          "The searchers' names, in the team's order.")
      .def(
          "positions",
          [](const py::object& self, std::size_t searcher) {
            const auto& t = self.cast<const MissionResult&>().track(searcher);
            return view<double>({static_cast<py::ssize_t>(t.poses.size()), 3}, {sizeof(Pose), sizeof(double)},
                                &t.poses.front().x, self);
          },
          py::arg("searcher") = 0,
          "K + 1 rows of (x east [m], y north [m], heading [rad] counter-clockwise from east) of one\n"
          "searcher, the start first.")
      .def(
          "belief",
          [](const py::object& self, std::size_t index) {
            return mass_view(self.cast<const MissionResult&>().snapshots.at(index).belief, self);
          },
          py::arg("index"),
          "The normalised posterior of snapshot `index` (see snapshot_times), rows south to north, the\n"
          "probability per cell.")
      .def(
          "belief_grid",
          [](const MissionResult& r, std::size_t index) {
            const Grid& g = r.snapshots.at(index).belief.grid();
            py::dict grid;
            grid["x_min"] = g.x_min;
            grid["y_min"] = g.y_min;
            grid["cell_size"] = g.cell_size;
            grid["columns"] = g.nx;
            grid["rows"] = g.ny;
            return grid;
          },
          py::arg("index"),
          "The grid of snapshot `index`: its west and south edges x_min, y_min [m], cell_size [m],\n"
          "columns and rows (it moves with the drift when the scenario's grid follows it).")
      .def_property_readonly(
          "snapshot_times",
          [](const MissionResult& r) {
            std::vector<double> t;
            for (const auto& s : r.snapshots) t.push_back(s.time);
            return t;
          },
          "The times of the kept beliefs [s].")
      .def(
          "detected",
          [](const py::object& self, std::size_t searcher) {
            const auto& t = self.cast<const MissionResult&>().track(searcher);
            return view<double>({static_cast<py::ssize_t>(t.detected.size())}, {sizeof(double)},
                                t.detected.data(), self);
          },
          py::arg("searcher") = 0,
          "K shares of p_k for one searcher: p_k split over the searchers that scanned, in proportion to\n"
          "the mass each would have detected alone. Summed over the team they are p_k.")
      .def_readonly("least_separation", &MissionResult::least_separation,
                    "The least distance between two flying searchers at any scan [m] (inf for one).")
      .def_property_readonly(
          "mean_time_to_detection",
          [](const MissionResult& r) {
            py::dict d;
            d["within_search"] = r.mttd.within_search;
            d["lower_bound"] = r.mttd.lower_bound;
            d["estimate"] = r.mttd.estimate;
            d["tail_hazard"] = r.mttd.tail_hazard;
            d["undetected"] = r.mttd.undetected;
            return d;
          },
          "Eq. (10) from the finite search [s]: within_search (Σ t_k p_k), lower_bound (plus Q_K t_{K+1}),\n"
          "estimate (plus a geometric tail), tail_hazard, undetected (Q_K).")
      .def("cumulative_pod_at", &MissionResult::cumulative_pod_at, py::arg("time"),
           "P at the scan at or before `time` [s].");

  py::class_<StopRequest, std::shared_ptr<StopRequest>>(
      m, "Stop", "A request to stop a mission, to set from any thread (castaway.run's `stop`).")
      .def(py::init<>())
      .def(
          "set", [](StopRequest& r) { r.requested = true; },
          "Asks the mission to stop: it ends within a scan or a planner evaluation.")
      .def(
          "is_set", [](const StopRequest& r) { return r.requested.load(); }, "Whether a stop was asked for.");

  m.def(
      "run",
      [](const Scenario& scenario, const std::function<void(int, int, double)>& progress,
         const std::shared_ptr<StopRequest>& stop) {
        return fly_watched([&](const Hook& hook,
                               const std::atomic<bool>* flag) { return run_scenario(scenario, hook, flag); },
                           progress, stop);
      },
      py::arg("scenario"), py::arg("progress") = nullptr, py::arg("stop") = nullptr,
      "Flies the scenario's mission, as `castaway run` does (the same P_k, bit for bit), and returns\n"
      "its MissionResult. Times are in seconds, positions in metres. `progress(step, steps, P)`,\n"
      "if given, is called after every scan. The GIL is released while the mission flies. Ctrl-C\n"
      "(on the main thread) stops it within a scan or a planner evaluation and raises\n"
      "KeyboardInterrupt whose `result` is the partial result; `stop`, a castaway.Stop set from\n"
      "another thread, stops it as soon, and the partial result (interrupted) is returned.");
  m.def(
      "summary",
      [](const Scenario& scenario, const MissionResult& result) {
        return py::module_::import("json").attr("loads")(json_text(summary_json(scenario, result)));
      },
      py::arg("scenario"), py::arg("result"),
      "The result's summary as a dict: the summary.json `castaway run` writes.");

  py::class_<Communication>(
      m, "Communication",
      "The links of a decentralised search: each searcher filters its own scans and those\n"
      "it receives, and plans on that belief (docs/model.md).")
      .def(py::init([](double range, double loss, int latency, std::uint64_t seed, const std::string& plans,
                       bool positions_known) {
             Communication c;
             c.range = range;
             c.loss = loss;
             c.latency = latency;
             c.seed = seed;
             if (plans == "joint") {
               c.plans = PlanKnowledge::joint;
             } else if (plans == "last_received") {
               c.plans = PlanKnowledge::last_received;
             } else if (plans == "none") {
               c.plans = PlanKnowledge::none;
             } else {
               throw py::value_error("Communication.plans: '" + plans +
                                     "' is not one of joint, last_received, none");
             }
             c.positions_known = positions_known;
             c.validate();
             return c;
           }),
           py::arg("range") = std::numeric_limits<double>::infinity(), py::arg("loss") = 0.0,
           py::arg("latency") = 0, py::arg("seed") = 1, py::arg("plans") = "joint",
           py::arg("positions_known") = true,
           "A message (a scan and a plan) is lost beyond `range` [m] or at random with probability `loss`\n"
           "(drawn from `seed`), and arrives `latency` scans late; `plans` is what a searcher knows of the\n"
           "others' plans ('joint': it plans for the team on its own belief; 'last_received'; 'none');\n"
           "positions_known: each knows where the others are (as from transponders) and keeps apart.")
      .def_readonly("range", &Communication::range, "[m]")
      .def_readonly("loss", &Communication::loss)
      .def_readonly("latency", &Communication::latency, "[scans]")
      .def_readonly("positions_known", &Communication::positions_known)
      .def_property_readonly("plans", [](const Communication& c) { return to_string(c.plans); });

  // Search problems built from objects, and flown with any planner (one written in Python too).
  py::class_<SearchProblem>(
      m, "SearchProblem",
      "A whole search: the prior, how the target moves, the team and the mission's timing.")
      .def(py::init([](const Belief& prior, std::shared_ptr<MotionModel> motion,
                       std::vector<Searcher> searchers, double duration, double dt,
                       std::vector<double> snapshot_times, double separation, double prior_age, int threads,
                       std::shared_ptr<Area> land, std::vector<NoFlyZone> no_fly,
                       std::optional<Communication> communication) {
             SearchProblem p;
             p.communication = std::move(communication);
             p.prior = prior;
             if (land) {
               // The target is afloat: the prior's mass on land is removed (and reported).
               p.prior_on_land = remove_land(p.prior, *land);
               p.land = std::move(land);
             }
             p.no_fly = std::move(no_fly);
             p.motion = std::move(motion);
             p.searchers = std::move(searchers);
             p.options.duration = duration;
             p.options.dt = dt;
             p.options.snapshot_times = std::move(snapshot_times);
             p.options.threads = threads;
             p.separation = separation;
             p.prior_age = prior_age;
             p.validate();
             return p;
           }),
           py::arg("prior"), py::arg("motion"), py::arg("searchers"), py::arg("duration") = 300.0,
           py::arg("dt") = 1.0, py::arg("snapshot_times") = std::vector<double>{},
           py::arg("separation") = SearchProblem::kDefaultSeparation, py::arg("prior_age") = 0.0,
           py::arg("threads") = 0, py::arg("land") = nullptr, py::arg("no_fly") = std::vector<NoFlyZone>{},
           py::arg("communication") = py::none(),
           "The prior Belief, a MotionModel, the Searchers (distinct names), the search time and scan\n"
           "period [s], the times to keep the belief at [s], the least distance between searchers [m]\n"
           "(0: none), how long before the search the prior holds [s], threads (0: every core), the land\n"
           "of a coast (an Area: the prior's mass on it is removed; give the same land to a LeewayDrift\n"
           "for objects to strand) and the no-fly zones every planner keeps out of. Raises ValueError\n"
           "naming the field outside its limits. With `communication` (a Communication) the search is\n"
           "decentralised: each searcher plans on its own belief (run_mission flies it, not Mission).")
      .def_property_readonly(
          "prior", [](const SearchProblem& p) { return p.prior; }, "The prior (a copy).")
      .def_property_readonly(
          "motion", [](const SearchProblem& p) { return std::const_pointer_cast<MotionModel>(p.motion); })
      .def_readonly("searchers", &SearchProblem::searchers)
      .def_property_readonly(
          "duration", [](const SearchProblem& p) { return p.options.duration; }, "[s]")
      .def_property_readonly(
          "dt", [](const SearchProblem& p) { return p.options.dt; }, "[s]")
      .def_property_readonly(
          "snapshot_times", [](const SearchProblem& p) { return p.options.snapshot_times; }, "[s]")
      .def_property_readonly("scans", [](const SearchProblem& p) { return p.options.scans(); })
      .def_readonly("separation", &SearchProblem::separation, "[m]")
      .def_readonly("prior_age", &SearchProblem::prior_age, "[s]")
      .def_readonly("prior_on_land", &SearchProblem::prior_on_land,
                    "The share of the prior removed as on land.")
      .def_readonly("no_fly", &SearchProblem::no_fly)
      .def_property_readonly(
          "decentralised", [](const SearchProblem& p) { return p.communication.has_value(); },
          "Whether each searcher plans on its own belief (a scenario's team.planning).");

  m.def(
      "run_mission",
      [](const SearchProblem& problem, Planner& planner,
         const std::function<void(int, int, double)>& progress, const std::shared_ptr<StopRequest>& stop) {
        return fly_watched(
            [&](const Hook& hook, const std::atomic<bool>* flag) {
              SearchProblem p = problem;
              p.options.progress = hook;
              p.options.stop = flag;
              return run_mission(p, planner);
            },
            progress, stop);
      },
      py::arg("problem"), py::arg("planner"), py::arg("progress") = nullptr, py::arg("stop") = nullptr,
      "Flies `problem` with `planner` (any castaway.Planner, one written in Python too): plan,\n"
      "advance, predict, observe, record, every scan. Progress, Ctrl-C and `stop` as castaway.run.");

  py::class_<Prepared>(m, "PreparedScenario", "A scenario ready to fly: its search problem and planner.")
      .def_readonly("problem", &Prepared::problem)
      .def_readonly("planner", &Prepared::planner);
  m.def(
      "prepare",
      [](const Scenario& scenario) {
        PreparedScenario p = castaway::prepare(scenario);
        return Prepared{std::move(p.problem), std::shared_ptr<Planner>(std::move(p.planner))};
      },
      py::arg("scenario"),
      "The scenario's search problem (prior less its mass on land, motion, team, timing) and planner,\n"
      "to fly with run_mission or step by step with Mission. Raises ScenarioError as `castaway run`\n"
      "refuses.");

  // A mission one step at a time.
  py::class_<Mission>(
      m, "Mission",
      "A centralised search flown one step at a time: for research loops and learning\n"
      "environments. Each step is advance() (the searchers fly their commands), predict() (the\n"
      "belief over the step, Eq. (1)) and observe() (the scans at its end, none detecting,\n"
      "Eq. (2)–(9)); advance and predict in either order, observe last. plan(planner) may come\n"
      "before any step. Planning whenever needs_plan(planner) says so, with planner.reset()\n"
      "first, gives castaway.run_mission's result bit for bit.")
      .def(py::init([](const SearchProblem& problem) { return std::make_unique<Mission>(problem); }),
           py::arg("problem"), "Raises ValueError for an invalid or a decentralised problem.")
      .def_property_readonly("step", &Mission::step, "Scans observed so far, k.")
      .def_property_readonly("total_steps", &Mission::total_steps, "K.")
      .def_property_readonly("done", &Mission::done)
      .def_property_readonly("time", &Mission::time, "Of the belief [s].")
      .def_property_readonly(
          "poses",
          [](const Mission& mission) {
            const auto p = mission.poses();
            return std::vector<Pose>(p.begin(), p.end());
          },
          "Where each searcher is now.")
      .def_property_readonly(
          "belief", [](const Mission& mission) { return mission.filter().normalized_belief(); },
          "The posterior, normalised (a copy).")
      .def_property_readonly(
          "cumulative_pod", [](const Mission& mission) { return mission.filter().cumulative_pod(); }, "P_k.")
      .def("flies", &Mission::flies, py::arg("searcher"), "Whether the searcher flies the next step.")
      .def("needs_plan", &Mission::needs_plan, py::arg("planner"),
           "Whether run_mission would ask `planner` for a plan now.")
      .def("plan", &Mission::plan, py::arg("planner"), py::call_guard<py::gil_scoped_release>(),
           "Asks `planner` for the team's plan from here, as run_mission does; the next steps fly it.")
      .def(
          "advance",
          [](Mission& mission, const std::optional<std::vector<double>>& turn_rates) {
            if (turn_rates) {
              mission.advance(*turn_rates);
            } else {
              mission.advance();
            }
          },
          py::arg("turn_rates") = py::none(),
          "Flies the next step: the plan's next commands, or `turn_rates` [rad/s], one per searcher, in\n"
          "place of the plan (clamped to each vehicle's limit, corrected by the no-fly rule).")
      .def("predict", &Mission::predict, py::call_guard<py::gil_scoped_release>(),
           "Predicts the belief over the step, Eq. (1).")
      .def("observe", &Mission::observe, py::call_guard<py::gil_scoped_release>(),
           py::return_value_policy::copy,
           "The scans of the searchers that flew the step, none detecting: its StepRecord.")
      .def(
          "result", [](const Mission& mission) { return std::make_shared<MissionResult>(mission.result()); },
          "What was flown so far (a copy).")
      .def(
          "finish", [](Mission& mission) { return std::make_shared<MissionResult>(mission.finish()); },
          "The result, handed over (interrupted when it ends before its last step); the mission is then\n"
          "spent.");

  // Monte Carlo evaluation and comparison.
  py::class_<Evaluation>(
      m, "Evaluation",
      "Empirical against predicted detection: trials that sample the truth along the flown path.")
      .def_readonly("trials", &Evaluation::trials)
      .def_readonly("detected", &Evaluation::detected, "Trials that ended in a detection.")
      .def_property_readonly(
          "time", [](const Evaluation& e) { return py::array_t<double>(e.time.size(), e.time.data()); },
          "t_k [s].")
      .def_property_readonly(
          "predicted",
          [](const Evaluation& e) { return py::array_t<double>(e.predicted.size(), e.predicted.data()); },
          "The filter's P_k.")
      .def_property_readonly(
          "empirical",
          [](const Evaluation& e) { return py::array_t<double>(e.empirical.size(), e.empirical.data()); },
          "The share of trials detected by t_k.")
      .def_property_readonly(
          "lower", [](const Evaluation& e) { return py::array_t<double>(e.lower.size(), e.lower.data()); },
          "Wilson band of `empirical`, lower edge.")
      .def_property_readonly(
          "upper", [](const Evaluation& e) { return py::array_t<double>(e.upper.size(), e.upper.data()); },
          "Wilson band of `empirical`, upper edge.")
      .def_property_readonly(
          "detection_time",
          [](const Evaluation& e) {
            return py::array_t<double>(e.detection_time.size(), e.detection_time.data());
          },
          "Per trial [s]; negative when not detected.")
      .def_readonly("restricted_mttd_empirical", &Evaluation::restricted_mttd_empirical,
                    "E[min(T, t_K)] [s].")
      .def_readonly("restricted_mttd_predicted", &Evaluation::restricted_mttd_predicted, "[s]")
      .def_readonly("restricted_mttd_standard_error", &Evaluation::restricted_mttd_standard_error, "[s]")
      .def_readonly("seconds", &Evaluation::seconds, "Wall time of the trials [s].")
      .def("scan_at", &Evaluation::scan_at, py::arg("time"),
           "Index of the last scan at or before `time` [s].")
      .def("largest_z", &Evaluation::largest_z,
           "Largest |empirical − predicted| in binomial standard errors of the prediction.");
  m.def(
      "evaluate",
      [](const SearchProblem& problem, const MissionResult& result, int trials, std::uint64_t seed,
         int threads, double confidence) {
        TrialOptions o;
        o.trials = trials;
        o.seed = seed;
        o.threads = threads;
        o.confidence = confidence;
        o.validate();
        py::gil_scoped_release release;
        return evaluate_mission(problem, result, o);
      },
      py::arg("problem"), py::arg("result"), py::arg("trials") = TrialOptions{}.trials, py::arg("seed") = 1,
      py::arg("threads") = 0, py::arg("confidence") = 0.95,
      "Monte Carlo trials of `result`, flown on `problem`: true targets drawn from the prior and moved\n"
      "by the motion model's own continuous displacement, detected from each sensor's likelihood.\n"
      "Trial i draws from its own generator seeded by (seed, i): the same for any thread count.");

  py::class_<ComparisonRow>(m, "ComparisonRow", "One planner on one scenario, flown and checked by trials.")
      .def_readonly("scenario", &ComparisonRow::scenario)
      .def_readonly("planner", &ComparisonRow::planner)
      .def_readonly("times", &ComparisonRow::times, "The scenario's report times [s].")
      .def_readonly("predicted", &ComparisonRow::predicted, "The filter's P at those times.")
      .def_readonly("empirical", &ComparisonRow::empirical, "The share of trials detected by then.")
      .def_readonly("lower", &ComparisonRow::lower)
      .def_readonly("upper", &ComparisonRow::upper)
      .def_readonly("restricted_mttd_empirical", &ComparisonRow::restricted_mttd_empirical, "[s]")
      .def_readonly("restricted_mttd_standard_error", &ComparisonRow::restricted_mttd_standard_error, "[s]")
      .def_readonly("compute_per_simulated_second", &ComparisonRow::compute_per_simulated_second)
      .def_property_readonly(
          "mission", [](const ComparisonRow& r) { return std::make_shared<MissionResult>(r.mission); },
          "What the planner flew (a copy).");
  m.def("planner_names", &planner_names, "The planners compare_planners and with_named_planner know.");
  m.def("with_named_planner", &with_named_planner, py::arg("scenario"), py::arg("planner"),
        "The scenario with its planner replaced by a named one with default settings (planner_names()).");
  m.def("randomized_scenarios", &randomized_scenarios, py::arg("base"), py::arg("count"), py::arg("seed") = 1,
        "`count` variants of `base`: the prior moved and scaled, the start and the drift direction\n"
        "drawn from `seed` (names end in -random-<k>).");
  m.def(
      "compare_planners",
      [](const std::vector<Scenario>& scenarios, const std::vector<std::string>& planners, int trials,
         std::uint64_t seed, int threads) {
        TrialOptions o;
        o.trials = trials;
        o.seed = seed;
        o.threads = threads;
        o.validate();
        py::gil_scoped_release release;
        return compare_planners(scenarios, planners, o);
      },
      py::arg("scenarios"), py::arg("planners"), py::arg("trials") = 2000, py::arg("seed") = 1,
      py::arg("threads") = 0,
      "Flies every named planner on every scenario and checks each by `trials` Monte Carlo trials.");
  m.def("comparison_markdown", &comparison_markdown, py::arg("rows"), "The comparison as a Markdown table.");
  m.def("comparison_csv", &comparison_csv, py::arg("rows"), "The comparison as CSV.");

  // The files the team loads.
  py::register_exception<OutputRefused>(m, "OutputRefused", PyExc_OSError);
  m.attr("OutputRefused").attr("__doc__") =
      "An output folder castaway may not write: it holds results and replace was not asked for, it\n"
      "holds files castaway did not write, it is not a folder, or another run holds it.";
  m.def(
      "write_outputs",
      [](const Scenario& scenario, const MissionResult& result, const std::string& folder, bool replace) {
        std::vector<std::string> entries = mission_output_files(scenario);
        py::gil_scoped_release release;
        try {
          OutputFolder out(folder, entries, replace);
          (void)write_mission_outputs(out, "", scenario, result);
          out.commit();
        } catch (const OutputRefused& e) {
          // The command line's message, with this call's own way to replace earlier results.
          std::string message = e.what();
          if (const auto at = message.find("pass --force"); at != std::string::npos)
            message.replace(at, std::string("pass --force").size(), "pass replace=True");
          throw OutputRefused(message);
        }
        return entries;
      },
      py::arg("scenario"), py::arg("result"), py::arg("folder"), py::arg("replace") = false,
      "Writes what `castaway run` writes into `folder`: summary.json, trajectory.csv, the figures and,\n"
      "for a scenario with positions on the Earth, search.geojson, search.kml, probability.nc and each\n"
      "aircraft's route (.plan for QGroundControl, .waypoints). Staged, then moved into place: a\n"
      "failure leaves earlier results as they were. Raises OutputRefused for a folder holding results\n"
      "(unless `replace`) or files castaway did not write. Returns the names written.");
  py::class_<Route>(m, "Route",
                    "An aircraft's planned track thinned to waypoints, as its autopilot flies it.")
      .def_readonly("searcher", &Route::searcher)
      .def_property_readonly(
          "waypoints",
          [](const Route& r) {
            py::array_t<double> a({static_cast<py::ssize_t>(r.waypoints.size()), py::ssize_t{3}});
            auto w = a.mutable_unchecked<2>();
            for (std::size_t i = 0; i < r.waypoints.size(); ++i) {
              const auto k = static_cast<py::ssize_t>(i);
              w(k, 0) = r.waypoints[i].time;
              w(k, 1) = r.waypoints[i].x;
              w(k, 2) = r.waypoints[i].y;
            }
            return a;
          },
          "Rows of (time [s] on the mission clock, x east [m], y north [m]), the launch first.")
      .def_readonly("tolerance", &Route::tolerance, "[m]")
      .def_readonly("deviation", &Route::deviation, "The most a planned scan lies from its leg [m].")
      .def_readonly("timed_deviation", &Route::timed_deviation,
                    "The most a planned scan lies from the route's position at its time [m].");
  m.def(
      "route",
      [](const SearchProblem& problem, const MissionResult& result, std::size_t searcher, double tolerance) {
        RouteOptions options;
        options.tolerance = tolerance;
        options.validate();
        const Searcher& s = problem.searchers.at(searcher);
        return thin_track(result.track(searcher), problem.options.dt, options, problem.no_fly, s.altitude);
      },
      py::arg("problem"), py::arg("result"), py::arg("searcher") = 0,
      py::arg("tolerance") = RouteOptions{}.tolerance,
      "The searcher's flown track thinned to waypoints (Douglas-Peucker on the distance at the same\n"
      "time): every planned scan within `tolerance` [m] of where the route puts it then, no leg across\n"
      "a no-fly zone.");
  m.def(
      "route_pod",
      [](const SearchProblem& problem, const MissionResult& result, const std::vector<Route>& routes) {
        const RouteCheck c = check_routes(problem, result, routes);
        return py::make_tuple(c.planned_pod, c.route_pod);
      },
      py::arg("problem"), py::arg("result"), py::arg("routes"),
      "(P_K as planned, P_K flying `routes`, one per searcher, through the filter).");
  m.def(
      "qgc_plan",
      [](const Route& route, const Searcher& aircraft, const geo::LocalFrame& frame) {
        return qgc_plan(route, aircraft, frame);
      },
      py::arg("route"), py::arg("aircraft"), py::arg("frame"),
      "The route as a QGroundControl plan file (JSON text): a waypoint per route point at the\n"
      "aircraft's altitude, positions from `frame`.");
  m.def("waypoint_list", &waypoint_list, py::arg("route"), py::arg("aircraft"), py::arg("frame"),
        "The route as a MAVLink waypoint list (QGC WPL 110 text).");
  m.def(
      "search_kml",
      [](const Scenario& scenario, const MissionResult& result) {
        return search_kml(scenario, result, std::span<const RouteLine>{}, std::span<const MapOverlay>{});
      },
      py::arg("scenario"), py::arg("result"),
      "The search as KML text for Google Earth (the features of search_geojson, with time spans);\n"
      "write_outputs adds the routes and the probability map as ground overlays.");
  m.def(
      "search_geojson",
      [](const Scenario& scenario, const MissionResult& result) {
        return search_geojson(scenario, result, std::span<const RouteLine>{});
      },
      py::arg("scenario"), py::arg("result"),
      "The search as a GeoJSON FeatureCollection text (WGS84): each aircraft's flown path, the datum,\n"
      "the no-fly zones and the 50/90/95 % regions at the report times. Raises ValueError for a\n"
      "scenario without positions on the Earth.");
}

}  // namespace castaway::python
