// Wind and current fields and the leeway of a drifting object as Python objects, with the local
// frame that maps positions on the Earth to the metric frame the search runs in.
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "castaway/core/area.hpp"
#include "castaway/core/field.hpp"
#include "castaway/core/leeway.hpp"
#include "castaway/core/leeway_drift.hpp"
#include "castaway/geo/local_frame.hpp"
#include "castaway/geo/netcdf_field.hpp"
#include "castaway/geo/utc_time.hpp"
#include "module.hpp"

namespace castaway::python {
namespace {

FieldFallback fallback_of(const std::optional<std::array<double, 2>>& value) {
  FieldFallback f{value};
  f.validate();
  return f;
}

}  // namespace

void bind_fields(py::module_& m) {
  py::class_<geo::LocalFrame>(m, "LocalFrame",
                              "The local metric frame of a search: x east, y north of `origin` [m] (a local\n"
                              "tangent plane, GeographicLib's LocalCartesian).")
      .def(py::init([](double latitude, double longitude) {
             return geo::LocalFrame(geo::GeoPoint{latitude, longitude});
           }),
           py::arg("latitude"), py::arg("longitude"),
           "The frame whose origin is (latitude, longitude) [deg].")
      .def(
          "to_local",
          [](const geo::LocalFrame& f, double latitude, double longitude) {
            return f.to_local(geo::GeoPoint{latitude, longitude});
          },
          py::arg("latitude"), py::arg("longitude"), "(x, y) [m] of a point on the Earth [deg].")
      .def(
          "to_geographic",
          [](const geo::LocalFrame& f, double x, double y) {
            const geo::GeoPoint p = f.to_geographic({x, y});
            return py::make_tuple(p.latitude, p.longitude);
          },
          py::arg("x"), py::arg("y"), "(latitude, longitude) [deg] of the frame point (x, y) [m].");

  py::class_<VectorField, std::shared_ptr<VectorField>>(
      m, "VectorField",
      "A 2-vector field [m/s] in the frame's axes, varying over the frame [m] and the mission clock [s].")
      .def("value", &VectorField::value, py::arg("x"), py::arg("y"), py::arg("t"),
           "The vector (east, north) [m/s] at (x, y) [m], time t [s]; ValueError outside its data\n"
           "(unless it has a fallback).")
      .def("covers", &VectorField::covers, py::arg("x"), py::arg("y"), py::arg("t"),
           "Whether it has data there (the fallback aside).")
      .def_property_readonly("time_coverage", &VectorField::time_coverage, "[first, last] [s] of its data.")
      .def_property_readonly("description", &VectorField::description, "Its source and variable.");
  py::class_<ConstantField, VectorField, std::shared_ptr<ConstantField>>(m, "ConstantField",
                                                                         "One vector everywhere, always.")
      .def(py::init<std::array<double, 2>, std::string>(), py::arg("vector"),
           py::arg("description") = "constant field", "`vector` (east, north) [m/s].");
  py::class_<TimeSeriesField, VectorField, std::shared_ptr<TimeSeriesField>>(
      m, "TimeSeriesField", "The same vector everywhere, linear in time between the given times.")
      .def(py::init([](std::vector<double> times, std::vector<std::array<double, 2>> vectors,
                       std::string description, const std::optional<std::array<double, 2>>& fallback) {
             return std::make_shared<TimeSeriesField>(std::move(times), std::move(vectors),
                                                      std::move(description), fallback_of(fallback));
           }),
           py::arg("times"), py::arg("vectors"), py::arg("description") = "time series",
           py::arg("fallback") = py::none(),
           "`times` [s] on the mission clock, strictly increasing; `vectors` (east, north) [m/s], one per\n"
           "time; outside them `fallback` [m/s], or ValueError without one.");
  m.def(
      "read_netcdf_field",
      [](const std::string& path, const std::string& quantity, const geo::LocalFrame& frame,
         const std::string& clock_zero,
         const std::optional<std::array<double, 2>>& fallback) -> std::shared_ptr<VectorField> {
        if (quantity != "wind" && quantity != "current")
          throw py::value_error("read_netcdf_field: quantity must be 'wind' or 'current', not '" + quantity +
                                "'");
        geo::NetcdfFieldOptions options;
        options.fallback = fallback_of(fallback);
        const geo::UtcTime zero = geo::parse_utc_time(clock_zero);
        py::gil_scoped_release release;
        return geo::read_netcdf_field(
            path, quantity == "wind" ? geo::FieldQuantity::wind : geo::FieldQuantity::current, frame, zero,
            options);
      },
      py::arg("path"), py::arg("quantity"), py::arg("frame"), py::arg("clock_zero"),
      py::arg("fallback") = py::none(),
      "The wind ('wind': x_wind_10m/y_wind_10m or eastward/northward_wind) or surface current ('current')\n"
      "of a CF NetCDF file, in `frame`'s axes on the mission clock whose zero is `clock_zero` (ISO 8601\n"
      "UTC, e.g. '2016-01-14T00:30:00Z'): bilinear in space, linear in time. Raises ValueError naming\n"
      "the file and the variable.");

  m.def(
      "leeway_classes",
      [] {
        std::vector<std::pair<std::string, std::string>> classes;
        for (const auto& c : leeway_classes()) classes.emplace_back(c.key, c.description);
        return classes;
      },
      "The leeway table's object classes: (key, description) pairs, e.g. ('LIFE-RAFT-DB-11', ...).");
  py::class_<LeewayDrift, MotionModel, std::shared_ptr<LeewayDrift>>(
      m, "LeewayDrift",
      "A drifting object by its leeway class, through wind and current fields that vary over the area\n"
      "and the hours: downwind and crosswind leeway on two branches with jibing, plus the current\n"
      "(docs/model.md).")
      .def(py::init([](const std::string& object_class, std::shared_ptr<VectorField> wind,
                       std::shared_ptr<VectorField> current, double jibing_rate, double drift_start,
                       double prediction_interval, std::shared_ptr<Area> land) {
             if (!wind) throw py::value_error("LeewayDrift: a wind field is needed");
             LeewayDriftParameters p;
             p.leeway.object_class = object_class;
             p.leeway.jibing_rate = jibing_rate;
             p.drift_start = drift_start;
             p.prediction_interval = prediction_interval;
             p.validate();
             return std::make_shared<LeewayDrift>(p, std::move(wind), std::move(current), std::move(land));
           }),
           py::arg("object_class"), py::arg("wind"), py::arg("current") = nullptr,
           py::arg("jibing_rate") = LeewayParameters::kDefaultJibingRate, py::arg("drift_start") = 0.0,
           py::arg("prediction_interval") = LeewayDriftParameters{}.prediction_interval,
           py::arg("land") = nullptr,
           "`object_class` a key of leeway_classes() (any case); the 10 m `wind` and the surface `current`\n"
           "(None: none) as VectorFields; the rate of jibing between the branches [1/s]; when it began to\n"
           "drift on the mission clock [s] (-prior_age for a prior that holds at the datum); the mass moved\n"
           "every prediction_interval [s]; objects driven onto `land` (an Area, None: none) strand there.");
}

}  // namespace castaway::python
