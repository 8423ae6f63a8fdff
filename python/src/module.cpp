// castaway's Python module (_castaway, imported by the castaway package): the library's layers as
// Python objects (core.cpp, fields.cpp, planners.cpp, missions.cpp), and C++ errors as Python exceptions with
// the command line's messages.
#include "module.hpp"

#include <pybind11/pybind11.h>

#include <exception>

#include "castaway/core/field.hpp"
#include "castaway/core/parameter_error.hpp"
#include "castaway/geo/netcdf_field.hpp"
#include "castaway/scenario/scenario.hpp"

PYBIND11_MODULE(_castaway, m) {
  using namespace castaway;
  using namespace castaway::python;
  m.doc() = "castaway: Bayesian search planning for a lost target (the C++ library's bindings)";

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
    } catch (const FieldCoverageError& e) {  // a point or time outside a field's data
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const geo::FieldFileError& e) {  // a field file that cannot be used
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  m.attr("ScenarioError").attr("__doc__") =
      "A scenario that cannot be used: `file`, `line` (1-based, 0 when unknown), `key` and "
      "`constraint` say where and why; str() is the message castaway's command line prints.";

  bind_core(m);
  bind_fields(m);
  bind_planners(m);
  bind_missions(m);
}
