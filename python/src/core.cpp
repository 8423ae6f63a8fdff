// The core layer as Python objects: grids, poses and vehicles, beliefs and priors, sensors (also
// sensors written in Python), detection tables, motion models, the filter and searchers.
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <utility>

#include "castaway/core/area.hpp"
#include "castaway/core/filter.hpp"
#include "castaway/core/predict.hpp"
#include "castaway/core/prior.hpp"
#include "castaway/core/searcher.hpp"
#include "castaway/core/sensor.hpp"
#include "castaway/core/vehicle.hpp"
#include "module.hpp"

namespace castaway::python {

py::array_t<double> mass_view(const Belief& belief, const py::handle& owner) {
  const Grid& g = belief.grid();
  return view<double>({g.ny, g.nx}, {static_cast<py::ssize_t>(g.nx * sizeof(double)), sizeof(double)},
                      belief.cell_mass().data(), owner);
}

namespace {

//! A sensor model written in Python: a subclass of castaway.SensorModel that defines
//! detection_probability(ground_range) and name(). It is read only where it is tabulated (a
//! DetectionTable), with the GIL held: the filter and planners then use the table.
class PySensorModel final : public SensorModel {
 public:
  [[nodiscard]] double detection_probability(double ground_range) const override {
    PYBIND11_OVERRIDE_PURE(double, SensorModel, detection_probability, ground_range);
  }
  [[nodiscard]] double range_below(double threshold) const override {
    PYBIND11_OVERRIDE(double, SensorModel, range_below, threshold);
  }
  [[nodiscard]] std::string name() const override {
    PYBIND11_OVERRIDE_PURE(std::string, SensorModel, name, );
  }
  [[nodiscard]] std::unique_ptr<SensorModel> clone() const override {
    throw std::logic_error(
        "a sensor model written in Python cannot be copied in C++; tabulate it "
        "(castaway.DetectionTable) instead");
  }
};

Grid make_grid(double x_min, double y_min, double cell_size, int columns, int rows) {
  Grid g{x_min, y_min, cell_size, columns, rows};
  g.validate();
  return g;
}

Belief make_belief(const Grid& grid,
                   const py::array_t<double, py::array::c_style | py::array::forcecast>& mass,
                   double outside_mass) {
  grid.validate();
  if (mass.ndim() != 2 || mass.shape(0) != grid.ny || mass.shape(1) != grid.nx)
    throw py::value_error("Belief: mass must be an array of (rows, columns) = (" + std::to_string(grid.ny) +
                          ", " + std::to_string(grid.nx) + ") cells, rows south to north");
  std::vector<double> cells(mass.data(), mass.data() + mass.size());
  for (double c : cells)
    if (!(c >= 0.0) || !std::isfinite(c))
      throw py::value_error("Belief: every cell mass must be finite and >= 0");
  if (!(outside_mass >= 0.0) || !std::isfinite(outside_mass))
    throw py::value_error("Belief: outside_mass must be finite and >= 0");
  return Belief(grid, std::move(cells), outside_mass);
}

std::string pose_repr(const Pose& p) {
  return "Pose(x=" + std::to_string(p.x) + ", y=" + std::to_string(p.y) +
         ", heading=" + std::to_string(p.heading) + ")";
}

}  // namespace

void bind_core(py::module_& m) {
  py::class_<Grid>(
      m, "Grid",
      "A regular grid of square cells over the search area, in the local frame (x east, y north) "
      "[m]. Rows run south to north, columns west to east.")
      .def(py::init(&make_grid), py::arg("x_min") = Grid{}.x_min, py::arg("y_min") = Grid{}.y_min,
           py::arg("cell_size") = Grid{}.cell_size, py::arg("columns") = Grid{}.nx,
           py::arg("rows") = Grid{}.ny,
           "A grid whose west and south edges are x_min, y_min [m], of `columns` × `rows` cells of side\n"
           "cell_size [m]; the defaults are the paper's 4 km square of 25 m cells. Raises ValueError\n"
           "naming the field outside its limits.")
      .def_static(
          "centered",
          [](double cx, double cy, double width, double height, double cell_size) {
            Grid g = Grid::centered(cx, cy, width, height, cell_size);
            g.validate();
            return g;
          },
          py::arg("x"), py::arg("y"), py::arg("width"), py::arg("height"), py::arg("cell_size"),
          "The grid of square cells centred on (x, y) [m] covering at least width × height [m].")
      .def_readonly("x_min", &Grid::x_min, "West edge [m].")
      .def_readonly("y_min", &Grid::y_min, "South edge [m].")
      .def_readonly("cell_size", &Grid::cell_size, "Side of a cell [m].")
      .def_readonly("columns", &Grid::nx)
      .def_readonly("rows", &Grid::ny)
      .def_property_readonly("x_max", &Grid::x_max, "East edge [m].")
      .def_property_readonly("y_max", &Grid::y_max, "North edge [m].")
      .def_property_readonly("cell_count", &Grid::cell_count)
      .def(
          "cell_of",
          [](const Grid& g, double x, double y) -> py::object {
            const auto c = g.cell_of(x, y);
            if (!c) return py::none();
            return py::make_tuple(c->j, c->i);
          },
          py::arg("x"), py::arg("y"),
          "The (row, column) of the cell holding (x, y) [m], or None outside the grid.")
      .def(
          "centers",
          [](const Grid& g) {
            py::array_t<double> x(g.nx), y(g.ny);
            for (int i = 0; i < g.nx; ++i) x.mutable_at(i) = g.center_x(i);
            for (int j = 0; j < g.ny; ++j) y.mutable_at(j) = g.center_y(j);
            return py::make_tuple(x, y);
          },
          "The cell centres: (x of each column, y of each row) [m].")
      .def("__repr__", [](const Grid& g) {
        return "Grid(x_min=" + std::to_string(g.x_min) + ", y_min=" + std::to_string(g.y_min) +
               ", cell_size=" + std::to_string(g.cell_size) + ", columns=" + std::to_string(g.nx) +
               ", rows=" + std::to_string(g.ny) + ")";
      });

  py::class_<Pose>(m, "Pose",
                   "Where a searcher is: x east [m], y north [m], heading [rad] counter-clockwise from east.")
      .def(py::init([](double x, double y, double heading) {
             return Pose{x, y, heading};
           }),
           py::arg("x") = 0.0, py::arg("y") = 0.0, py::arg("heading") = 0.0)
      .def_readwrite("x", &Pose::x, "East [m].")
      .def_readwrite("y", &Pose::y, "North [m].")
      .def_readwrite("heading", &Pose::heading, "Direction of travel, counter-clockwise from east [rad].")
      .def("__repr__", &pose_repr);

  py::class_<VehicleParameters>(m, "Vehicle", "A constant-speed, turn-rate-limited aircraft, Eq. (13)–(17).")
      .def(
          py::init([](double speed, double max_turn_rate) {
            VehicleParameters v;
            v.speed = speed;
            v.max_turn_rate = max_turn_rate;
            v.validate();
            return v;
          }),
          py::arg("speed") = VehicleParameters{}.speed,
          py::arg("max_turn_rate") = VehicleParameters{}.max_turn_rate,
          "Ground speed [m/s] and the largest turn rate [rad/s] (the paper's 50 m/s and 1.1607 rad/s, a 6 g\n"
          "turn).")
      .def_readonly("speed", &VehicleParameters::speed, "Ground speed [m/s].")
      .def_readonly("max_turn_rate", &VehicleParameters::max_turn_rate, "Largest turn rate [rad/s].");

  m.def("advance", &advance, py::arg("pose"), py::arg("turn_rate"), py::arg("speed"), py::arg("dt"),
        "The pose after holding `turn_rate` [rad/s] for `dt` [s] at `speed` [m/s], Eq. (13)–(17).");

  py::class_<Belief>(m, "Belief",
                     "The target's probability mass per grid cell, and the mass outside the grid (never "
                     "detectable, never renormalised away).")
      .def(py::init(&make_belief), py::arg("grid"), py::arg("mass"), py::arg("outside_mass") = 0.0,
           "A belief on `grid` with cell masses `mass` (rows, columns; a copy is kept).")
      .def_property_readonly(
          "grid", [](const Belief& b) { return b.grid(); }, "Its grid (a copy).")
      .def_property_readonly(
          "mass", [](const py::object& self) { return mass_view(self.cast<const Belief&>(), self); },
          "The cell masses (rows south to north, columns west to east): a read-only view that keeps the\n"
          "belief alive.")
      .def_property_readonly("outside_mass", &Belief::outside_mass, "The mass outside the grid.")
      .def_property_readonly("grid_mass", &Belief::grid_mass, "Σ cell masses.")
      .def_property_readonly("total_mass", &Belief::total_mass, "Σ cell masses + outside_mass.")
      .def("mean", &Belief::grid_mean, "Mean position of the grid mass (x, y) [m].")
      .def("covariance", &Belief::grid_covariance, "Covariance of the grid mass (xx, xy, yy) [m²].")
      .def(
          "normalized",
          [](const Belief& b) {
            Belief n = b;
            n.normalize();
            return n;
          },
          "A copy scaled so that its total mass is one.")
      .def("coarsened", &Belief::coarsened, py::arg("factor"),
           "The same mass on cells `factor` times larger (the sum of each factor × factor block).")
      .def_property_readonly("layer_count", &Belief::layer_count,
                             "States of a layered motion model (1 without layers).")
      .def("__repr__", [](const Belief& b) {
        return "<castaway.Belief " + std::to_string(b.grid().ny) + " x " + std::to_string(b.grid().nx) +
               " cells, total mass " + std::to_string(b.total_mass()) + ">";
      });

  // Priors: what is known of the target's position before the search.
  py::class_<GaussianPrior>(m, "GaussianPrior",
                            "A normal distribution: mean (x, y) [m], covariance (xx, xy, yy) [m²].")
      .def(py::init([](std::array<double, 2> mean, std::array<double, 3> covariance) {
             GaussianPrior p{mean, covariance};
             p.validate();
             return p;
           }),
           py::arg("mean") = GaussianPrior{}.mean, py::arg("covariance") = GaussianPrior{}.covariance)
      .def_readonly("mean", &GaussianPrior::mean)
      .def_readonly("covariance", &GaussianPrior::covariance);
  py::class_<GaussianMixturePrior>(m, "GaussianMixturePrior",
                                   "Weighted normal distributions (datums of several reports).")
      .def(py::init([](const std::vector<std::pair<double, GaussianPrior>>& components) {
             GaussianMixturePrior p;
             for (const auto& [w, g] : components) p.components.push_back({w, g});
             p.validate();
             return p;
           }),
           py::arg("components"), "From (weight, GaussianPrior) pairs; the weights are normalised.");
  py::class_<RectanglePrior>(m, "RectanglePrior", "Uniform over an axis-aligned rectangle [m].")
      .def(py::init([](std::array<double, 2> min, std::array<double, 2> max) {
             RectanglePrior p{min, max};
             p.validate();
             return p;
           }),
           py::arg("min"), py::arg("max"), "South-west and north-east corners (x, y) [m].");
  py::class_<PolygonPrior>(m, "PolygonPrior", "Uniform over a simple polygon [m].")
      .def(py::init([](std::vector<std::array<double, 2>> vertices) {
             PolygonPrior p{std::move(vertices)};
             p.validate();
             return p;
           }),
           py::arg("vertices"));
  m.def(
      "prior_belief",
      [](const Grid& grid, const Prior& prior) {
        grid.validate();
        return make_prior_belief(grid, prior);
      },
      py::arg("grid"), py::arg("prior"),
      "The prior's probability mass on each cell of `grid` (the cell integrals), the rest outside.");

  // Areas: the land of a coast, the footprints of no-fly zones.
  py::class_<Area, std::shared_ptr<Area>>(
      m, "Area",
      "Polygons of the local frame [m] (the land of a coast, a no-fly zone's\n"
      "footprint): a point is in the area when it is in one of them.")
      .def(py::init([](const std::vector<std::vector<std::vector<std::array<double, 2>>>>& polygons) {
             std::vector<Polygon> rings;
             for (const auto& p : polygons) {
               if (p.empty()) throw py::value_error("Area: a polygon needs its outer ring");
               rings.push_back(Polygon{p.front(), {p.begin() + 1, p.end()}});
             }
             return std::make_shared<Area>(std::move(rings));
           }),
           py::arg("polygons"),
           "Each polygon a list of rings, the outer first and then its holes, each ring a list of (x, y)\n"
           "[m] in either orientation, the first vertex not repeated.")
      .def(
          "contains",
          [](const Area& a, double x, double y) {
            return a.contains({x, y});
          },
          py::arg("x"), py::arg("y"))
      .def(
          "distance",
          [](const Area& a, double x, double y) {
            return a.distance(std::array<double, 2>{x, y});
          },
          py::arg("x"), py::arg("y"), "Distance to the area [m]: 0 inside.")
      .def_property_readonly("bounds", &Area::bounds, "(x_min, y_min, x_max, y_max) [m].");
  py::class_<NoFlyZone>(m, "NoFlyZone", "An area searchers must not fly into, within an altitude band [m].")
      .def(py::init([](std::string name, const Area& area, double floor, double ceiling) {
             NoFlyZone z{std::move(name), area, floor, ceiling};
             z.validate();
             return z;
           }),
           py::arg("name"), py::arg("area"), py::arg("floor") = -std::numeric_limits<double>::infinity(),
           py::arg("ceiling") = std::numeric_limits<double>::infinity(),
           "`name` (a label), its Area, and the band of altitudes [m] it applies in (every one by default).")
      .def_readonly("name", &NoFlyZone::name)
      .def_readonly("floor", &NoFlyZone::floor)
      .def_readonly("ceiling", &NoFlyZone::ceiling);

  // Sensors.
  py::class_<SensorModel, PySensorModel, std::shared_ptr<SensorModel>>(
      m, "SensorModel",
      "A sensor whose detection likelihood depends only on the ground range. Subclass it in Python\n"
      "and define detection_probability(ground_range) -> float (P(D | r), r in metres) and name() ->\n"
      "str (call super().__init__()); a DetectionTable of it is what the filter and planners use, so it\n"
      "is called only while the table is made.")
      .def(py::init<>())
      .def("detection_probability", &SensorModel::detection_probability, py::arg("ground_range"),
           "P(D | r): the probability of detecting a target at ground range r [m] in one scan.")
      .def("range_below", &SensorModel::range_below, py::arg("threshold"),
           "The smallest range [m] beyond which P(D | r) stays below `threshold`.")
      .def("name", &SensorModel::name);
  py::class_<RadarParameters>(m, "RadarParameters", "The paper's radar, Eq. (19)–(21).")
      .def(py::init([](double p_std, double d_std, double altitude, double alpha, double alpha_std) {
             RadarParameters p{p_std, d_std, altitude, alpha, alpha_std};
             p.validate();
             return p;
           }),
           py::arg("p_std") = RadarParameters{}.p_std, py::arg("d_std") = RadarParameters{}.d_std,
           py::arg("altitude") = RadarParameters{}.altitude, py::arg("alpha") = RadarParameters{}.alpha,
           py::arg("alpha_std") = RadarParameters{}.alpha_std,
           "P_std at the reference slant distance d_std [m], the height h [m], attenuations α, α_std [1/m].")
      .def_readonly("p_std", &RadarParameters::p_std)
      .def_readonly("d_std", &RadarParameters::d_std)
      .def_readonly("altitude", &RadarParameters::altitude)
      .def_readonly("alpha", &RadarParameters::alpha)
      .def_readonly("alpha_std", &RadarParameters::alpha_std);
  py::class_<RadarSensor, SensorModel, std::shared_ptr<RadarSensor>>(
      m, "RadarSensor",
      "P(D | r) = P_std (d_std / d)^4 exp(−2 (α d − α_std d_std)), d = √(h² + r²), Eq. (19)–(21).")
      .def(py::init<RadarParameters>(), py::arg("parameters") = RadarParameters{})
      .def_property_readonly("parameters", &RadarSensor::parameters);
  py::class_<DiscParameters>(m, "DiscParameters", "A disc of constant P(D) with a raised-cosine edge.")
      .def(py::init([](double p_max, double radius, double edge_width) {
             DiscParameters p{p_max, radius, edge_width};
             p.validate();
             return p;
           }),
           py::arg("p_max") = DiscParameters{}.p_max, py::arg("radius") = DiscParameters{}.radius,
           py::arg("edge_width") = DiscParameters{}.edge_width,
           "p_max inside `radius` [m], falling to 0 over edge_width [m].");
  py::class_<DiscSensor, SensorModel, std::shared_ptr<DiscSensor>>(m, "DiscSensor",
                                                                   "A disc sensor (DiscParameters).")
      .def(py::init<DiscParameters>(), py::arg("parameters") = DiscParameters{});

  py::class_<DetectionTable, std::shared_ptr<DetectionTable>>(
      m, "DetectionTable",
      "A sensor's detection likelihood tabulated against squared ground range, evaluated on the cells\n"
      "within window_radius of the sensor (beyond it P(D | r) < threshold and is taken as 0).")
      .def(py::init<const SensorModel&, double, int>(), py::arg("sensor"),
           py::arg("threshold") = DetectionTable::kDefaultThreshold,
           py::arg("samples") = DetectionTable::kDefaultSamples,
           "Tabulates `sensor` (any SensorModel, one written in Python too) at `samples` nodes; the\n"
           "likelihood below `threshold` is neglected.")
      .def_property_readonly("window_radius", &DetectionTable::window_radius, "[m]")
      .def_property_readonly("threshold", &DetectionTable::threshold)
      .def_property_readonly("neglected_fraction", &DetectionTable::neglected_fraction,
                             "The share of the sweep integral the window leaves out.")
      .def_property_readonly("sweep_area", &DetectionTable::sweep_area, "∫ P(D | r) dA over the window [m²].")
      .def(
          "detection_probability",
          [](const DetectionTable& t, double r) { return t.detection_probability_sq(r * r); },
          py::arg("ground_range"), "The tabulated P(D | r), r [m].")
      .def(
          "detected_mass",
          [](const DetectionTable& t, const Belief& b, double x, double y) {
            return t.detected_mass(b.grid(), b.cell_mass(), x, y);
          },
          py::arg("belief"), py::arg("x"), py::arg("y"),
          "Σ mass · P(D | cell) for a scan from (x, y) [m]: the mass one scan would detect (1 − q, Eq. (5),\n"
          "for a normalised belief).")
      .def("truncated", &DetectionTable::truncated, py::arg("threshold"),
           "The same likelihood neglected below a larger threshold (a smaller window, for planning).");

  // Motion models: the prediction stage, Eq. (1).
  py::class_<MotionModel, std::shared_ptr<MotionModel>>(m, "MotionModel",
                                                        "How the target moves between scans.")
      .def_property_readonly("name", &MotionModel::name)
      .def_property_readonly("is_stationary", &MotionModel::is_stationary)
      .def(
          "predict",
          [](const MotionModel& model, const Belief& belief, double t, double dt) {
            Belief b = belief;
            py::gil_scoped_release release;
            model.predict(b, t, dt);
            return b;
          },
          py::arg("belief"), py::arg("t"), py::arg("dt"),
          "`belief` predicted from t over dt [s] (a new Belief).");
  py::class_<StationaryTarget, MotionModel, std::shared_ptr<StationaryTarget>>(m, "StationaryTarget",
                                                                               "A target that does not move.")
      .def(py::init<>());
  py::class_<WindDrift>(
      m, "WindDrift",
      "The paper's drift, Eq. (18): direction ~ N(direction_mean, direction_sd) [rad, counter-\n"
      "clockwise from east, towards]; wind speed ~ max_wind_speed · Beta(a, b) [m/s]; the target\n"
      "moves at leeway × the wind.")
      .def(py::init([](double direction_mean, double direction_sd, double speed_shape_a, double speed_shape_b,
                       double max_wind_speed, double leeway) {
             WindDrift w{direction_mean, direction_sd, speed_shape_a, speed_shape_b, max_wind_speed, leeway};
             w.validate();
             return w;
           }),
           py::arg("direction_mean") = WindDrift{}.direction_mean,
           py::arg("direction_sd") = WindDrift{}.direction_sd,
           py::arg("speed_shape_a") = WindDrift{}.speed_shape_a,
           py::arg("speed_shape_b") = WindDrift{}.speed_shape_b,
           py::arg("max_wind_speed") = WindDrift{}.max_wind_speed, py::arg("leeway") = WindDrift{}.leeway)
      .def("mean_velocity", &WindDrift::mean_velocity, "The mean drift (east, north) [m/s].");
  py::class_<KernelMotion, MotionModel, std::shared_ptr<KernelMotion>>(
      m, "KernelMotion", "A drift applied as one displacement kernel on every cell (a convolution).")
      .def(py::init([](const WindDrift& drift, bool follow_drift) {
             return std::make_shared<KernelMotion>(drift, ConvolutionMethod::automatic, follow_drift);
           }),
           py::arg("drift"), py::arg("follow_drift") = true,
           "The paper's wind drift; with follow_drift the grid moves with the mean drift.")
      .def_static(
          "drift_diffusion",
          [](std::array<double, 2> velocity, std::array<double, 3> diffusion, bool follow_drift) {
            return std::make_shared<KernelMotion>(velocity, diffusion, ConvolutionMethod::automatic,
                                                  follow_drift);
          },
          py::arg("velocity"), py::arg("diffusion"), py::arg("follow_drift") = true,
          "A constant drift (east, north) [m/s] with Gaussian diffusion (xx, xy, yy) [m²/s].")
      .def_property_readonly("frame_velocity", &KernelMotion::frame_velocity,
                             "How fast the grid moves [m/s].");

  // The filter, Eq. (1)–(10).
  py::class_<Scan>(m, "Scan",
                   "One sweep of a searcher's sensor: its time [s], the searcher's index, its pose.")
      .def(py::init([](double time, int searcher, const Pose& pose) {
             return Scan{time, searcher, pose};
           }),
           py::arg("time"), py::arg("searcher"), py::arg("pose"))
      .def_readonly("time", &Scan::time)
      .def_readonly("searcher", &Scan::searcher)
      .def_readonly("pose", &Scan::pose);
  py::class_<StepRecord>(m, "StepRecord", "What one scan without a detection tells, Eq. (5)–(9).")
      .def_readonly("step", &StepRecord::step, "k, counting scans from 1.")
      .def_readonly("time", &StepRecord::time, "k · dt [s].")
      .def_readonly("no_detection", &StepRecord::no_detection, "q_k, Eq. (5).")
      .def_readonly("first_detection", &StepRecord::first_detection, "p_k, Eq. (8).")
      .def_readonly("cumulative_pod", &StepRecord::cumulative_pod, "P_k = 1 − Q_k, Eq. (7).")
      .def_readonly("log_no_detection", &StepRecord::log_no_detection, "log Q_k, Eq. (6).")
      .def_readonly("outside_mass", &StepRecord::outside_mass, "Posterior mass outside the grid.")
      .def("__repr__", [](const StepRecord& r) {
        return "StepRecord(step=" + std::to_string(r.step) + ", P=" + std::to_string(r.cumulative_pod) + ")";
      });
  py::class_<SearchFilter>(m, "SearchFilter",
                           "The recursive Bayesian filter on the grid: predict (Eq. (1)), then observe the\n"
                           "scans of each step (Eq. (2)–(9)).")
      .def(py::init([](const Belief& prior, std::shared_ptr<MotionModel> motion,
                       std::vector<std::shared_ptr<DetectionTable>> sensors, double prediction_drift,
                       int max_scans_per_prediction) {
             FilterOptions options;
             options.prediction_drift = prediction_drift;
             options.max_scans_per_prediction = max_scans_per_prediction;
             if (!motion) throw py::value_error("SearchFilter: a motion model is needed");
             std::vector<std::shared_ptr<const DetectionTable>> tables(sensors.begin(), sensors.end());
             for (const auto& t : tables)
               if (!t) throw py::value_error("SearchFilter: every sensor must be a DetectionTable");
             return SearchFilter(prior, std::move(motion), std::move(tables), options);
           }),
           py::arg("prior"), py::arg("motion"), py::arg("sensors"),
           py::arg("prediction_drift") = FilterOptions{}.prediction_drift,
           py::arg("max_scans_per_prediction") = FilterOptions{}.max_scans_per_prediction,
           "A filter from `prior` with `motion` and one DetectionTable per searcher (Scan.searcher indexes\n"
           "them). Predictions are made in blocks while the mass moves less than prediction_drift cells.")
      .def(
          "predict",
          [](SearchFilter& f, double dt) {
            py::gil_scoped_release release;
            f.predict(dt);
          },
          py::arg("dt"), "Predicts the belief over dt [s], Eq. (1).")
      .def(
          "observe",
          [](SearchFilter& f, const std::vector<Scan>& scans) {
            py::gil_scoped_release release;
            return f.observe(scans);
          },
          py::arg("scans"), "Updates with the scans of one step, none detecting: one q_k (Eq. (2)–(9)).")
      .def(
          "observe_detection", [](SearchFilter& f, const Scan& scan) { return f.observe_detection(scan); },
          py::arg("scan"),
          "Updates with a scan that detected the target (posterior ∝ prior · P(D | x)); returns the\n"
          "probability of that detection.")
      .def_property_readonly(
          "belief", [](const SearchFilter& f) { return f.normalized_belief(); },
          "The posterior, normalised (a copy: the filter's own changes with every step).")
      .def_property_readonly("time", &SearchFilter::time, "Of the belief [s].")
      .def_property_readonly("step", &SearchFilter::step)
      .def_property_readonly("cumulative_pod", &SearchFilter::cumulative_pod, "P_k.")
      .def_property_readonly("log_no_detection", &SearchFilter::log_no_detection, "log Q_k.")
      .def_property_readonly("scans_per_prediction",
                             py::overload_cast<>(&SearchFilter::scans_per_prediction, py::const_));

  py::class_<Searcher>(m, "Searcher",
                       "One platform of the team: its name, airframe, sensor, start and hours.")
      .def(py::init([](std::string name, const VehicleParameters& vehicle,
                       std::shared_ptr<DetectionTable> detection, const Pose& start, double launch_time,
                       double endurance, double altitude) {
             Searcher s;
             s.name = std::move(name);
             s.vehicle = vehicle;
             s.detection = std::move(detection);
             s.start = start;
             s.launch_time = launch_time;
             s.endurance = endurance;
             s.altitude = altitude;
             s.validate();
             return s;
           }),
           py::arg("name"), py::arg("vehicle"), py::arg("detection"), py::arg("start"),
           py::arg("launch_time") = 0.0, py::arg("endurance") = std::numeric_limits<double>::infinity(),
           py::arg("altitude") = Searcher::kDefaultAltitude,
           "`name` (a label), the Vehicle, its sensor's DetectionTable, its start Pose, when it launches\n"
           "and how long it searches [s], its altitude [m] (which no-fly zones apply).")
      .def_readonly("name", &Searcher::name)
      .def_readonly("vehicle", &Searcher::vehicle)
      .def_property_readonly(
          "detection", [](const Searcher& s) { return std::const_pointer_cast<DetectionTable>(s.detection); })
      .def_readonly("start", &Searcher::start)
      .def_readonly("launch_time", &Searcher::launch_time)
      .def_readonly("endurance", &Searcher::endurance)
      .def_readonly("altitude", &Searcher::altitude);
}

}  // namespace castaway::python
