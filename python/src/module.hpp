#pragma once
// The parts of castaway's Python module (_castaway), each binding one layer of the library:
// core.cpp (grids, beliefs, sensors, motion, the filter, searchers), fields.cpp (wind and current
// fields, leeway, the local frame), planners.cpp (the planners,
// and planners written in Python), missions.cpp (scenarios, problems, missions flown whole or step
// by step, their results, evaluation and comparison, the output files).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <vector>

#include "castaway/core/belief.hpp"

namespace castaway::python {

namespace py = pybind11;

//! A read-only NumPy array of `shape` over `data` (strides in bytes), owned by `owner`: the Python
//! object holding the data stays alive as long as the array.
template <typename T>
py::array_t<T> view(std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides, const T* data,
                    const py::handle& owner) {
  py::array_t<T> a(std::move(shape), std::move(strides), data, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

//! The cell masses of `belief` as a read-only (rows, columns) view owned by `owner`.
py::array_t<double> mass_view(const Belief& belief, const py::handle& owner);

void bind_core(py::module_& m);
void bind_fields(py::module_& m);
void bind_planners(py::module_& m);
void bind_missions(py::module_& m);

}  // namespace castaway::python
