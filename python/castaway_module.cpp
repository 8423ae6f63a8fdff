// castaway's Python module (_castaway, imported by the castaway package): scenarios, missions and
// their results. Arrays of a result are NumPy views of the C++ data, not copies; each keeps the
// result it belongs to alive. Long calls release the GIL.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <signal.h>

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "castaway/core/parameter_error.hpp"
#include "castaway/report/report.hpp"
#include "castaway/scenario/scenario.hpp"

namespace py = pybind11;

namespace castaway::python {
namespace {

using Result = std::shared_ptr<MissionResult>;
static_assert(sizeof(Pose) == 3 * sizeof(double), "positions() views a Pose as three doubles");

//! A read-only NumPy array of `shape` over `data` (strides in bytes), owned by `owner`: the Python
//! object holding the data stays alive as long as the array.
template <typename T>
py::array_t<T> view(std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides, const T* data,
                    const py::handle& owner) {
  py::array_t<T> a(std::move(shape), std::move(strides), data, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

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

//! Runs the scenario's mission without the GIL, calling `progress` (if given) with the GIL after
//! every scan. Ctrl-C stops the mission, which returns what it flew so far, and raises
//! KeyboardInterrupt with that partial result as its `result` attribute; an exception raised by
//! `progress` stops it too, and propagates; `request`, set from another thread, stops it and the
//! partial result is returned.
Result run(const Scenario& scenario, const std::function<void(int, int, double)>& progress,
           const std::shared_ptr<StopRequest>& request) {
  std::atomic<bool> own{false};
  std::atomic<bool>& stop = request ? request->requested : own;
  std::unique_ptr<py::error_already_set> failure;
  const auto hook = [&](const MissionProgress& p) {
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
    *result = run_scenario(scenario, hook, &stop);
    interrupted = sigint.interrupted();
  }
  if (failure) throw std::move(*failure);
  if (interrupted) {
    py::object error =
        py::module_::import("builtins")
            .attr("KeyboardInterrupt")(
                "castaway.run: stopped by Ctrl-C; the partial result is this exception's `result`");
    error.attr("result") = py::cast(result);
    PyErr_SetObject(PyExc_KeyboardInterrupt, error.ptr());
    throw py::error_already_set();
  }
  return result;
}

}  // namespace
}  // namespace castaway::python

PYBIND11_MODULE(_castaway, m) {
  using namespace castaway;
  using namespace castaway::python;
  m.doc() = "castaway: Bayesian search planning for a lost target (the C++ library's bindings)";

  // C++ errors as Python exceptions, with the CLI's messages.
  static py::exception<ScenarioError> scenario_error(m, "ScenarioError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ScenarioError& e) {
      const py::object type = scenario_error;
      py::object error = type(e.what());
      error.attr("file") = e.file();
      error.attr("line") = e.line();
      error.attr("key") = e.key();
      error.attr("constraint") = e.constraint();
      PyErr_SetObject(scenario_error.ptr(), error.ptr());
    } catch (const ParameterError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  m.attr("ScenarioError").attr("__doc__") =
      "A scenario that cannot be used: `file`, `line` (1-based, 0 when unknown), `key` and "
      "`constraint` say where and why; str() is the message castaway's command line prints.";

  py::class_<Scenario>(m, "Scenario", "A validated search scenario (docs/scenario.md).")
      .def_readonly("name", &Scenario::name, "The scenario's name (a label).")
      .def_readonly("description", &Scenario::description)
      .def_readonly("source", &Scenario::source, "The file it was read from, or the label given.")
      .def_readonly("text", &Scenario::text, "The YAML text as read.")
      .def_readonly("duration", &Scenario::duration, "Search time [s].")
      .def_readonly("dt", &Scenario::dt, "Scan period [s].")
      .def_readonly("report_times", &Scenario::report_times, "Times P is reported at [s].")
      .def_readonly("snapshot_times", &Scenario::snapshot_times, "Times the belief is kept at [s].")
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
            const auto& r = self.cast<const MissionResult&>();
            const BeliefSnapshot& s = r.snapshots.at(index);
            const Grid& g = s.belief.grid();
            return view<double>({g.ny, g.nx},
                                {static_cast<py::ssize_t>(g.nx * sizeof(double)), sizeof(double)},
                                s.belief.cell_mass().data(), self);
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

  m.def("run", &run, py::arg("scenario"), py::arg("progress") = nullptr, py::arg("stop") = nullptr,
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
}
