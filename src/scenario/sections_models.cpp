// Internal to castaway::scenario: the sections that describe the world and the searcher (grid,
// prior, sensor, target, vehicle); sections.hpp.
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>
#include <system_error>

#include "castaway/core/field.hpp"
#include "castaway/core/leeway_drift.hpp"
#include "castaway/core/motion.hpp"
#include "castaway/core/parameter_error.hpp"
#include "castaway/geo/netcdf_field.hpp"
#include "sections.hpp"

namespace castaway::detail {

// ---------------------------------------------------------------------------------------------
// Sections

Grid parse_grid(const Reader& reader, const Located& at) {
  const Mapping map = reader.mapping(at);
  reader.allow(map, "grid");

  // The two forms: which one the first form-specific key picks, and no key of the other.
  const auto is_corner = [](const std::string& k) {
    return k == "x_min" || k == "y_min" || k == "columns" || k == "rows";
  };
  const auto is_centred = [](const std::string& k) { return k == "center" || k == "width" || k == "height"; };
  std::optional<bool> centred;
  for (const auto& entry : map.entries) {
    const bool corner_key = is_corner(entry.name);
    const bool centred_key = is_centred(entry.name);
    if (!corner_key && !centred_key) continue;
    if (!centred) {
      centred = centred_key;
    } else if (*centred != centred_key) {
      reader.fail(entry.value.key_line, entry.value.key,
                  "the corner form (x_min, y_min, columns, rows) and the centred form (center, width, "
                  "height) cannot be mixed");
    }
  }

  Grid grid;
  if (const auto* v = map.get("cell_size")) grid.cell_size = reader.number(*v);
  const std::string too_many =
      "must have at most " + format_number(Grid::kMaxCells) + " cells (800 MB a belief)";
  // A search keeps several beliefs (filter, planner copies, snapshots): say what this grid would need.
  auto memory = [](double cells) {
    return ": at 8 bytes a cell one belief alone would take " +
           format_number(std::round(cells * 8.0 / 1e9 * 10.0) / 10.0) + " GB";
  };
  if (centred.value_or(false)) {
    std::array<double, 2> center{0.0, 0.0};
    const Grid paper;  // the default extent, 4 km x 4 km, whatever the cell size
    double width = paper.x_max() - paper.x_min;
    double height = paper.y_max() - paper.y_min;
    if (const auto* v = map.get("center")) center = reader.position(*v);
    if (const auto* v = map.get("width")) width = reader.number(*v);
    if (const auto* v = map.get("height")) height = reader.number(*v);
    const double cells = std::ceil(width / grid.cell_size) * std::ceil(height / grid.cell_size);
    if (!(cells <= Grid::kMaxCells)) {
      reader.fail(at.key_line, at.key,
                  too_many + " (got about " + format_number(cells) + memory(cells) + ")");
    }
    grid = Grid::centered(center[0], center[1], width, height, grid.cell_size);
  } else {
    if (const auto* v = map.get("x_min")) grid.x_min = reader.number(*v);
    if (const auto* v = map.get("y_min")) grid.y_min = reader.number(*v);
    if (const auto* v = map.get("columns")) grid.nx = reader.integer(*v);
    if (const auto* v = map.get("rows")) grid.ny = reader.integer(*v);
    const double cells = static_cast<double>(grid.nx) * grid.ny;
    if (cells > Grid::kMaxCells) {
      reader.fail(at.key_line, at.key, too_many + " (got " + format_number(cells) + memory(cells) + ")");
    }
    if (!std::isfinite(grid.x_max()) || !std::isfinite(grid.y_max())) {
      reader.fail(at.key_line, at.key, "must have finite edges");
    }
  }
  reader.backstop(
      at.key_line, at.key, [&] { grid.validate(); }, &map);
  return grid;
}

struct SymmetricMatrix {
  double xx = 0.0, xy = 0.0, yy = 0.0;
  std::string written;  //!< " (got [[xx, xy], [yx, yy]])", as given
};

//! A 2 x 2 matrix [[xx, xy], [xy, yy]] in `unit`, symmetric to rounding (xy is then the mean of
//! the two off-diagonal entries). Definiteness is the caller's to check.
SymmetricMatrix read_symmetric_matrix(const Reader& reader, const Located& at, const std::string& unit) {
  const std::string constraint = "must be a 2x2 matrix [[xx, xy], [xy, yy]] in " + unit;
  const auto rows = reader.list(at, constraint);
  if (rows.size() != 2) reader.fail(at, constraint + " (got " + std::to_string(rows.size()) + " rows)");
  std::array<std::array<double, 2>, 2> c{};
  for (std::size_t r = 0; r < 2; ++r) {
    const auto row = reader.list(rows[r], constraint);
    if (row.size() != 2) {
      reader.fail(rows[r], constraint + " (got a row of " + std::to_string(row.size()) + ")");
    }
    c[r] = {reader.number(row[0]), reader.number(row[1])};
  }
  const double xx = c[0][0];
  const double yy = c[1][1];
  const double xy = c[0][1];
  const double yx = c[1][0];
  SymmetricMatrix m{xx, 0.5 * (xy + yx), yy,
                    " (got [[" + format_number(xx) + ", " + format_number(xy) + "], [" + format_number(yx) +
                        ", " + format_number(yy) + "]])"};
  if (std::abs(xy - yx) > 1e-12 * std::max({std::abs(xx), std::abs(yy), std::abs(xy), std::abs(yx)})) {
    reader.fail(at, "must be symmetric" + m.written);
  }
  return m;
}

//! mean, and sigma or covariance, of a Gaussian (the prior itself or a mixture component).
GaussianPrior parse_gaussian(const Reader& reader, const Mapping& map) {
  GaussianPrior gaussian;
  if (const auto* v = map.get("mean")) gaussian.mean = reader.position(*v);

  const Located* sigma = map.get("sigma");
  const Located* covariance = map.get("covariance");
  if (sigma && covariance) {
    const Located* second = map.position("sigma") > map.position("covariance") ? sigma : covariance;
    reader.fail(second->key_line, second->key, "give either sigma or covariance, not both");
  }
  if (sigma) {
    const double s = reader.number(*sigma);
    const double variance = s * s;
    if (!std::isfinite(variance) || variance <= 0.0) {
      reader.fail(*sigma,
                  "must be a number > 0 whose square is a finite, non-zero double" + got(sigma->node));
    }
    gaussian.covariance = {variance, 0.0, variance};
  }
  if (covariance) {
    const SymmetricMatrix c = read_symmetric_matrix(reader, *covariance, "m^2");
    const double determinant = c.xx * c.yy - c.xy * c.xy;
    if (!(c.xx > 0.0 && c.yy > 0.0 && determinant > 0.0) || !std::isfinite(determinant)) {
      reader.fail(*covariance, "must be positive definite (xx > 0, yy > 0, xx*yy - xy^2 > 0)" + c.written);
    }
    gaussian.covariance = {c.xx, c.xy, c.yy};
  }
  return gaussian;
}

std::optional<geo::GeoPoint> parse_geography(const Reader& reader, const Located& at) {
  const Mapping map = reader.mapping(at);
  reader.allow(map, "geography");
  const Located* origin = map.get("origin");
  if (!origin) return std::nullopt;
  return reader.geo_point(*origin);
}

std::optional<geo::GeoPoint> geographic_prior_position(const Reader& reader, const Located& at) {
  if (!at.node.IsMap()) return std::nullopt;
  const Mapping map = reader.mapping(at);
  std::string_view key = "mean";
  if (const auto* type = map.get("type")) {
    if (!type->node.IsScalar()) return std::nullopt;
    if (type->node.Scalar() == "datum_point") {
      key = "position";
    } else if (type->node.Scalar() != "gaussian") {
      return std::nullopt;
    }
  }
  const Located* position = map.get(key);
  if (!position || !position->node.IsMap()) return std::nullopt;
  // Another mapping is refused where the prior is read, as not a position.
  if (!position->node["latitude"] && !position->node["longitude"]) return std::nullopt;
  return reader.geo_point(*position);
}

std::optional<geo::UtcTime> mission_start_time(const Reader& reader, const Located& mission) {
  if (!mission.node.IsMap()) return std::nullopt;
  const Mapping map = reader.mapping(mission);
  if (const auto* v = map.get("start_time")) return reader.utc_time(*v);
  return std::nullopt;
}

//! IAMSAR's probable error E of a position is the radius of the circle holding it with 50 %
//! probability: for a circular Gaussian, E = σ √(2 ln 2) = 1.1774 σ.
constexpr double kProbableErrorPerSigma = 1.1774100225154747;  // sqrt(2 ln 2)
constexpr double kMetresPerNauticalMile = 1852.0;

//! The standard deviation [m] of a datum's Gaussian error from its IAMSAR probable error E:
//! `error` [m] or `error_nm` [NM], one of them required; σ = E / 1.1774. `type` names the prior in
//! the messages.
double probable_error_sigma(const Reader& reader, const Located& at, const Mapping& map,
                            const std::string& type) {
  const Located* error = map.get("error");
  const Located* error_nm = map.get("error_nm");
  if (error && error_nm) {
    const Located* second = map.position("error") > map.position("error_nm") ? error : error_nm;
    reader.fail(second->key_line, second->key, "give either error [m] or error_nm [NM], not both");
  }
  if (!error && !error_nm)
    reader.fail(at.key_line, at.key,
                "a " + type + " prior needs its probable position error: error [m] or error_nm [NM]");
  const double e = error ? reader.number(*error) : reader.number(*error_nm) * kMetresPerNauticalMile;
  return e / kProbableErrorPerSigma;
}

Prior parse_prior(const Reader& reader, const Located& at, PriorTime& time) {
  enum class Kind { gaussian, mixture, rectangle, polygon, datum_point, datum_line };
  const Mapping map = reader.mapping(at);
  Kind kind = Kind::gaussian;
  if (const auto* v = map.get("type")) {
    kind = reader.choice<Kind>(*v, {{"gaussian", Kind::gaussian},
                                    {"mixture", Kind::mixture},
                                    {"rectangle", Kind::rectangle},
                                    {"polygon", Kind::polygon},
                                    {"datum_point", Kind::datum_point},
                                    {"datum_line", Kind::datum_line}});
  }
  if (const auto* v = map.get("time")) {
    time.time = reader.utc_time(*v);
    time.line = v->line;
  }
  if (const auto* v = map.get("distress_until")) {
    time.distress_until = reader.utc_time(*v);
    time.distress_until_line = v->line;
  }

  Prior prior;
  switch (kind) {
    case Kind::datum_point: {
      reader.allow(map, "prior", "datum_point", "for a datum_point prior");
      const Located* position = map.get("position");
      if (!position)
        reader.fail(at.key_line, at.key,
                    "a datum_point prior needs its position: [x, y] or {latitude, longitude}");
      const double sigma = probable_error_sigma(reader, at, map, "datum_point");
      GaussianPrior gaussian;
      gaussian.mean = reader.position(*position);
      gaussian.covariance = {sigma * sigma, 0.0, sigma * sigma};
      prior = gaussian;
      break;
    }
    case Kind::datum_line: {
      reader.allow(map, "prior", "datum_line", "for a datum_line prior");
      const Located* waypoints = map.get("waypoints");
      if (!waypoints)
        reader.fail(at.key_line, at.key,
                    "a datum_line prior needs its waypoints: [[x, y] or {latitude, longitude}, ...]");
      LinePrior line;
      line.cross_track_sd = probable_error_sigma(reader, at, map, "datum_line");
      const std::string constraint =
          "must be a list of at least 2 waypoints, each [x, y] or {latitude, longitude}";
      const auto items = reader.list(*waypoints, constraint);
      if (items.size() < 2)
        reader.fail(*waypoints, constraint + " (got " + std::to_string(items.size()) + ")");
      if (items.size() > LinePrior::kMaxWaypoints) {
        reader.fail(*waypoints, "must have at most " + std::to_string(LinePrior::kMaxWaypoints) +
                                    " waypoints (got " + std::to_string(items.size()) + ")");
      }
      for (std::size_t k = 0; k < items.size(); ++k) {
        line.waypoints.push_back(reader.position(items[k]));
        if (k > 0 && line.waypoints[k] == line.waypoints[k - 1])
          reader.fail(items[k], "repeats waypoint " + std::to_string(k - 1) +
                                    ": consecutive waypoints must be distinct");
      }
      prior = std::move(line);
      break;
    }
    case Kind::gaussian: {
      reader.allow(map, "prior", "gaussian", "for a gaussian prior");
      prior = parse_gaussian(reader, map);
      break;
    }
    case Kind::mixture: {
      reader.allow(map, "prior", "mixture", "for a mixture prior");
      const Located* components = map.get("components");
      if (!components) reader.fail(at.key_line, at.key, "a mixture prior needs components: [...]");
      const auto items =
          reader.list(*components, "must be a non-empty list of {weight, mean, sigma | covariance}");
      if (items.empty())
        reader.fail(*components, "must be a non-empty list of {weight, mean, sigma | covariance}");
      GaussianMixturePrior mixture;
      for (const auto& item : items) {
        const Mapping component = reader.mapping(item);
        reader.allow(component, "prior.components[]", "", "for a mixture component");
        MixtureComponent c;
        if (const auto* v = component.get("weight")) c.weight = reader.number(*v);
        c.gaussian = parse_gaussian(reader, component);
        mixture.components.push_back(c);
      }
      prior = std::move(mixture);
      break;
    }
    case Kind::rectangle: {
      reader.allow(map, "prior", "rectangle", "for a rectangle prior");
      RectanglePrior rectangle;
      const Located* min = map.get("min");
      const Located* max = map.get("max");
      if (min) rectangle.min = reader.point(*min);
      if (max) rectangle.max = reader.point(*max);
      if (!(rectangle.max[0] > rectangle.min[0] && rectangle.max[1] > rectangle.min[1])) {
        const Located& where = max ? *max : (min ? *min : at);
        reader.fail(where.key_line, child_key(at.key, "max"),
                    "must exceed min in both coordinates (got min [" + format_number(rectangle.min[0]) +
                        ", " + format_number(rectangle.min[1]) + "], max [" +
                        format_number(rectangle.max[0]) + ", " + format_number(rectangle.max[1]) + "])");
      }
      prior = rectangle;
      break;
    }
    case Kind::polygon: {
      reader.allow(map, "prior", "polygon", "for a polygon prior");
      const Located* vertices = map.get("vertices");
      if (!vertices) reader.fail(at.key_line, at.key, "a polygon prior needs vertices: [[x, y], ...]");
      const std::string constraint = "must be a list of at least 3 vertices [[x, y], ...]";
      const auto items = reader.list(*vertices, constraint);
      if (items.size() < 3) {
        reader.fail(*vertices, constraint + " (got " + std::to_string(items.size()) + ")");
      }
      if (items.size() > PolygonPrior::kMaxVertices) {
        reader.fail(*vertices, "must have at most " + std::to_string(PolygonPrior::kMaxVertices) +
                                   " vertices (got " + std::to_string(items.size()) + ")");
      }
      PolygonPrior polygon;
      for (const auto& item : items) polygon.vertices.push_back(reader.position(item));
      if (const auto crossing = first_self_crossing(polygon.vertices))
        reader.fail(*vertices, "must be a simple polygon: " + crossing->describe(polygon.vertices.size()));
      const double area = polygon_area(polygon.vertices);
      if (!(std::abs(area) > 0.0) || !std::isfinite(area)) {
        reader.fail(*vertices, "must enclose a non-zero, finite area (got " + format_number(area) + " m^2)");
      }
      prior = std::move(polygon);
      break;
    }
  }
  reader.backstop(
      at.key_line, at.key, [&] { std::visit([](const auto& p) { p.validate(); }, prior); }, &map);
  return prior;
}

double degrees_to_radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

//! Of two keys that exclude each other, the one written second (where the error is reported).
const Located& second_of(const Mapping& map, std::string_view a, std::string_view b) {
  return map.position(a) > map.position(b) ? *map.get(a) : *map.get(b);
}

//! The scenario's σθ when none is given [deg]: the paper's value was lost (docs/scenario.md).
constexpr double kDefaultDirectionSdDeg = 15.0;

WindDrift parse_wind_drift(const Reader& reader, const Located& at, const Mapping& map) {
  WindDrift drift;  // a, b, v_max and leeway default to the paper's values
  drift.direction_sd = degrees_to_radians(kDefaultDirectionSdDeg);
  const Located* from = map.get("wind_from_deg");
  const Located* towards = map.get("drift_towards_deg");
  if (from && towards) {
    const Located& second = second_of(map, "wind_from_deg", "drift_towards_deg");
    reader.fail(second.key_line, second.key,
                "give either wind_from_deg (where the wind blows from) or drift_towards_deg (where the "
                "target drifts to), not both");
  }
  if (!from && !towards) {
    reader.fail(at.key_line, at.key,
                "a wind_drift target needs its direction: wind_from_deg (where the wind blows from) or "
                "drift_towards_deg (where the target drifts to), a compass bearing in degrees clockwise "
                "from north");
  }
  drift.direction_mean =
      from ? drift_direction_from_bearing(reader.number(*from), BearingConvention::wind_from)
           : drift_direction_from_bearing(reader.number(*towards), BearingConvention::drift_towards);
  if (const auto* v = map.get("direction_sd_deg")) {
    drift.direction_sd = degrees_to_radians(reader.number(*v));
  }
  if (const auto* v = map.get("speed_shape_a")) drift.speed_shape_a = reader.number(*v);
  if (const auto* v = map.get("speed_shape_b")) drift.speed_shape_b = reader.number(*v);
  if (const auto* v = map.get("max_wind_speed")) drift.max_wind_speed = reader.number(*v);
  if (const auto* v = map.get("leeway")) drift.leeway = reader.number(*v);
  reader.backstop(
      at.key_line, at.key, [&] { drift.validate(); }, &map);
  return drift;
}

DriftDiffusionSpec parse_drift_diffusion(const Reader& reader, const Located& at, const Mapping& map) {
  DriftDiffusionSpec spec;
  const Located* velocity = map.get("velocity");
  const Located* towards = map.get("drift_towards_deg");
  const Located* speed = map.get("drift_speed");
  if (velocity && (towards || speed)) {
    const Located& second = second_of(map, "velocity", towards ? "drift_towards_deg" : "drift_speed");
    reader.fail(second.key_line, second.key,
                "give the drift either as velocity: [vx, vy] or as drift_towards_deg with drift_speed, "
                "not both");
  }
  if (!velocity && !towards && !speed) {
    reader.fail(at.key_line, at.key,
                "a drift_diffusion target needs a drift: velocity: [vx, vy] in m/s, or drift_towards_deg "
                "(compass degrees) with drift_speed (m/s); velocity: [0, 0] for none");
  }
  if (velocity) {
    spec.velocity = reader.point(*velocity);
  } else {
    if (!towards)
      reader.fail(speed->key_line, speed->key, "needs drift_towards_deg, the direction of the drift");
    if (!speed)
      reader.fail(towards->key_line, towards->key, "needs drift_speed, the speed of the drift [m/s]");
    const double direction =
        drift_direction_from_bearing(reader.number(*towards), BearingConvention::drift_towards);
    const double v = reader.number(*speed);
    spec.velocity = {v * std::cos(direction), v * std::sin(direction)};
  }

  const Located* isotropic = map.get("diffusion");
  const Located* covariance = map.get("diffusion_covariance");
  if (isotropic && covariance) {
    const Located& second = second_of(map, "diffusion", "diffusion_covariance");
    reader.fail(second.key_line, second.key, "give either diffusion or diffusion_covariance, not both");
  }
  if (!isotropic && !covariance) {
    reader.fail(at.key_line, at.key,
                "a drift_diffusion target needs a diffusion: diffusion (isotropic, m^2/s) or "
                "diffusion_covariance [[xx, xy], [xy, yy]] (m^2/s); diffusion: 0 for none");
  }
  if (isotropic) {
    const double d = reader.number(*isotropic);
    spec.diffusion = {d, 0.0, d};
  } else {
    const SymmetricMatrix c = read_symmetric_matrix(reader, *covariance, "m^2/s");
    const double determinant = c.xx * c.yy - c.xy * c.xy;
    if (!(c.xx >= 0.0 && c.yy >= 0.0 && determinant >= 0.0) || !std::isfinite(determinant)) {
      reader.fail(*covariance,
                  "must be positive semi-definite (xx >= 0, yy >= 0, xx*yy - xy^2 >= 0)" + c.written);
    }
    spec.diffusion = {c.xx, c.xy, c.yy};
  }
  reader.backstop(
      at.key_line, at.key, [&] { spec.validate(); }, &map);
  return spec;
}

namespace {

//! "3", "-0.5", "1e-3": a number as the file could have written it, for summaries.
std::string short_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

//! One vector of a field [m/s] in the frame's axes (x east, y north at the origin), and how it
//! reads in a summary: {east, north}, or {speed, from_deg} (where it comes from, as winds are
//! reported) or {speed, towards_deg} (where it goes, as currents are reported).
struct FieldVector {
  std::array<double, 2> value{0.0, 0.0};
  std::string text;  //!< "10 m/s from 270°", "east 0.1, north 0.2 m/s"
};

FieldVector read_field_vector(const Reader& reader, const Located& at, const Mapping& map) {
  const Located* east = map.get("east");
  const Located* north = map.get("north");
  const Located* speed = map.get("speed");
  const Located* from = map.get("from_deg");
  const Located* towards = map.get("towards_deg");
  const char* component = east ? "east" : (north ? "north" : nullptr);
  const char* polar = speed ? "speed" : (from ? "from_deg" : (towards ? "towards_deg" : nullptr));
  if (component && polar) {
    const Located& second = second_of(map, component, polar);
    reader.fail(second.key_line, second.key,
                "give the vector either as east and north [m/s] or as speed [m/s] with from_deg or "
                "towards_deg, not both");
  }
  FieldVector v;
  if (component) {
    if (!east || !north)
      reader.fail(at.key_line, at.key, "a vector given by components needs both east and north [m/s]");
    v.value = {reader.number(*east), reader.number(*north)};
    v.text = "east " + short_number(v.value[0]) + ", north " + short_number(v.value[1]) + " m/s";
    return v;
  }
  if (!speed)
    reader.fail(
        at.key_line, at.key,
        "needs a vector: east and north [m/s], or speed [m/s] with from_deg (the compass bearing it "
        "comes from, as winds are reported) or towards_deg (the bearing it goes to, as currents are)");
  if (from && towards) {
    const Located& second = second_of(map, "from_deg", "towards_deg");
    reader.fail(second.key_line, second.key,
                "give either from_deg (where it comes from) or towards_deg (where it goes to), not both");
  }
  if (!from && !towards)
    reader.fail(speed->key_line, speed->key,
                "needs its direction: from_deg (the compass bearing it comes from, as winds are reported) "
                "or towards_deg (the bearing it goes to, as currents are)");
  const double magnitude = reader.number(*speed);
  const double bearing = reader.number(from ? *from : *towards);
  // Wrapped in degrees first, where it is exact, so that any finite bearing works.
  const double goes_to = degrees_to_radians(std::remainder(from ? bearing + 180.0 : bearing, 360.0));
  v.value = {magnitude * std::sin(goes_to), magnitude * std::cos(goes_to)};
  v.text = short_number(magnitude) + " m/s " + (from ? "from " : "towards ") + short_number(bearing) + "°";
  return v;
}

//! A wind or current field: `file:` (a CF NetCDF file, with an optional `fallback`), `constant:`
//! or `series:` (with an optional `fallback`).
FieldSpec parse_field(const Reader& reader, const Located& at, geo::FieldQuantity quantity,
                      const std::optional<geo::UtcTime>& start_time, FieldLines& lines) {
  const Mapping map = reader.mapping(at);
  reader.allow(map, at.key);
  const Located* file = map.get("file");
  const Located* constant = map.get("constant");
  const Located* series = map.get("series");
  const Located* fallback = map.get("fallback");
  const char* source_name = nullptr;
  for (const char* name : {"file", "constant", "series"}) {
    if (!map.get(name)) continue;
    if (source_name) {
      const Located& second = second_of(map, source_name, name);
      reader.fail(second.key_line, second.key, "give one of file, constant and series, not two");
    }
    source_name = name;
  }
  const Located* source = source_name ? map.get(source_name) : nullptr;
  if (!source)
    reader.fail(at.key_line, at.key,
                "needs its values: file: <a CF NetCDF file>, constant: {east, north} or {speed, from_deg | "
                "towards_deg}, or series: [{time, ...}, ...]");
  lines.key = source->key;
  lines.line = source->key_line;

  FieldSpec spec;
  std::string fallback_text;
  if (fallback) {
    if (constant)
      reader.fail(fallback->key_line, fallback->key,
                  "is for a file or a series, outside their coverage: a constant covers everything");
    const Mapping values = reader.mapping(*fallback);
    reader.allow(values, fallback->key);
    const FieldVector v = read_field_vector(reader, *fallback, values);
    spec.fallback = v.value;
    fallback_text = ", fallback " + v.text;
    lines.fallback = fallback->key_line;
  }

  if (constant) {
    const Mapping values = reader.mapping(*constant);
    reader.allow(values, constant->key);
    const FieldVector v = read_field_vector(reader, *constant, values);
    spec.field = std::make_shared<const ConstantField>(v.value, constant->key);
    spec.summary = "constant " + v.text;
  } else if (series) {
    const std::string constraint =
        "must be a non-empty list of {time, east, north} or {time, speed, "
        "from_deg | towards_deg}";
    const auto items = reader.list(*series, constraint);
    if (items.empty()) reader.fail(*series, constraint);
    std::vector<double> times;
    std::vector<std::array<double, 2>> vectors;
    for (const Located& item : items) {
      const Mapping values = reader.mapping(item);
      reader.allow(values, series->key + "[]");
      const Located* time = values.get("time");
      if (!time) reader.fail(item.line, item.key, "needs its time: an ISO 8601 date-time");
      const geo::UtcTime instant = reader.utc_time(*time);
      if (!start_time)
        reader.fail(*time,
                    "a series' times need mission.start_time, the instant of the mission clock's zero");
      const double t = geo::seconds_between(*start_time, instant);
      if (!times.empty() && !(t > times.back()))
        reader.fail(*time, "must be after the time before it, " +
                               geo::format_utc_time(geo::UtcTime{start_time->seconds + times.back()}) +
                               " (got " + geo::format_utc_time(instant) + ")");
      times.push_back(t);
      vectors.push_back(read_field_vector(reader, item, values).value);
    }
    const std::string first = geo::format_utc_time(geo::UtcTime{start_time->seconds + times.front()});
    const std::string last = geo::format_utc_time(geo::UtcTime{start_time->seconds + times.back()});
    reader.backstop(series->key_line, series->key, [&] {
      spec.field =
          std::make_shared<const TimeSeriesField>(times, vectors, series->key, FieldFallback{spec.fallback});
    });
    spec.summary = "series of " + std::to_string(times.size()) +
                   (times.size() == 1 ? " value at " : " values from ") + first +
                   (times.size() == 1 ? "" : " to " + last);
  } else {
    // A path, the only kind of key that names a file: relative to the scenario file's folder.
    constexpr std::size_t kMaxPathLength = 4096;
    const std::string written = reader.label(*file, kMaxPathLength, false, true);
    if (!reader.frame())
      reader.fail(*file,
                  "a field file needs the local frame's origin, to place its grid: give geography.origin: "
                  "{latitude, longitude}, or a geographic prior position");
    if (!start_time)
      reader.fail(*file,
                  "a field file needs mission.start_time, the instant of the mission clock's zero, to read "
                  "its times against");
    std::filesystem::path path(written);
    if (path.is_relative()) path = std::filesystem::path(reader.source()).parent_path() / path;
    path = path.lexically_normal();
    std::error_code error;
    const auto status = std::filesystem::status(path, error);
    if (!std::filesystem::is_regular_file(status))
      reader.fail(*file, path.string() + ": " +
                             (std::filesystem::exists(status) ? "not a regular file" : "no such file") +
                             " (a relative path is relative to the scenario file's folder)");
    geo::NetcdfFieldOptions options;
    options.fallback.value = spec.fallback;
    try {
      spec.field = geo::read_netcdf_field(path, quantity, *reader.frame(), *start_time, options);
    } catch (const geo::FieldFileError& e) {
      reader.fail(*file, e.what());
    } catch (const std::logic_error& e) {
      reader.fail(*file, path.string() + ": " + e.what());
    }
    spec.file = path.string();
    spec.summary = "file " + spec.field->description();
  }
  spec.summary += fallback_text;
  return spec;
}

LeewaySpec parse_leeway(const Reader& reader, const Located& at, const Mapping& map,
                        const std::optional<geo::UtcTime>& start_time, TargetLines& lines) {
  LeewaySpec spec;
  const Located* object_class = map.get("object_class");
  if (!object_class)
    reader.fail(at.key_line, at.key,
                "a leeway target needs its object_class, a class of the leeway table (e.g. LIFE-RAFT-DB-11, "
                "PIW-1; docs/scenario.md lists them)");
  try {
    // As the table spells it: the key is matched ignoring case.
    spec.leeway.object_class = leeway_class(reader.label(*object_class, kMaxNameLength, false, true)).key;
  } catch (const ParameterError& e) {
    reader.fail(*object_class, e.constraint() + " (the classes: docs/scenario.md, data/leeway-classes.csv)");
  }
  if (const auto* v = map.get("jibing_per_hour")) spec.leeway.jibing_rate = reader.number(*v) / 3600.0;
  if (const auto* v = map.get("prediction_interval")) spec.prediction_interval = reader.number(*v);
  const Located* wind = map.get("wind");
  if (!wind)
    reader.fail(at.key_line, at.key,
                "a leeway target needs its wind: wind: {file: ...}, {constant: ...} or {series: [...]}");
  spec.wind = parse_field(reader, *wind, geo::FieldQuantity::wind, start_time, lines.wind);
  if (const auto* current = map.get("current"))
    spec.current = parse_field(reader, *current, geo::FieldQuantity::current, start_time, lines.current);
  reader.backstop(
      at.key_line, at.key,
      [&] {
        LeewayDriftParameters p;
        p.leeway = spec.leeway;
        p.prediction_interval = spec.prediction_interval;
        p.validate();
      },
      &map);
  return spec;
}

}  // namespace

MotionSpec parse_target(const Reader& reader, const Located& at, TargetLines& lines,
                        const std::optional<geo::UtcTime>& start_time) {
  enum class Kind { stationary, wind_drift, drift_diffusion, leeway };
  const Mapping map = reader.mapping(at);
  Kind kind = Kind::stationary;
  if (const auto* v = map.get("motion")) {
    kind = reader.choice<Kind>(*v, {{"static", Kind::stationary},
                                    {"wind_drift", Kind::wind_drift},
                                    {"drift_diffusion", Kind::drift_diffusion},
                                    {"leeway", Kind::leeway}});
  }

  MotionSpec spec;
  switch (kind) {
    case Kind::stationary:
      reader.allow(map, "target", "static", "for a static target");
      return spec;
    case Kind::wind_drift:
      reader.allow(map, "target", "wind_drift", "for a wind_drift target");
      spec.model = parse_wind_drift(reader, at, map);
      break;
    case Kind::drift_diffusion:
      reader.allow(map, "target", "drift_diffusion", "for a drift_diffusion target");
      spec.model = parse_drift_diffusion(reader, at, map);
      break;
    case Kind::leeway:
      reader.allow(map, "target", "leeway", "for a leeway target");
      spec.model = parse_leeway(reader, at, map, start_time, lines);
      return spec;
  }
  if (const auto* v = map.get("convolution")) {
    spec.convolution = reader.choice<ConvolutionMethod>(*v, {{"automatic", ConvolutionMethod::automatic},
                                                             {"direct", ConvolutionMethod::direct},
                                                             {"separable", ConvolutionMethod::separable},
                                                             {"fft", ConvolutionMethod::fft}});
    lines.convolution = v->line;
  }
  if (const auto* v = map.get("follow_drift")) spec.follow_drift = reader.boolean(*v);
  return spec;
}

std::unique_ptr<KernelMotion> make_kernel_motion(const MotionSpec& motion) {
  return std::visit(
      [&](const auto& model) -> std::unique_ptr<KernelMotion> {
        using M = std::decay_t<decltype(model)>;
        if constexpr (std::is_same_v<M, StationaryTargetSpec> || std::is_same_v<M, LeewaySpec>) {
          return nullptr;
        } else if constexpr (std::is_same_v<M, WindDrift>) {
          return std::make_unique<KernelMotion>(model, motion.convolution, motion.follow_drift);
        } else {
          model.validate();
          return std::make_unique<KernelMotion>(model.velocity, model.diffusion, motion.convolution,
                                                motion.follow_drift);
        }
      },
      motion.model);
}

void check_convolution(const Scenario& s) {
  if (s.motion.convolution != ConvolutionMethod::separable) return;
  const auto motion = make_kernel_motion(s.motion);
  if (!motion || motion->kernel(s.dt, s.grid.cell_size).separable()) return;
  throw std::invalid_argument(
      "target.convolution: separable needs a displacement kernel that factors into x and y parts, and "
      "this one does not for a " +
      format_number(s.dt) + " s step on " + format_number(s.grid.cell_size) +
      " m cells (a wind drift with direction_sd_deg > 0, or a correlated diffusion_covariance): use "
      "automatic, direct or fft");
}

namespace {
//! The airframe and start keys of a vehicle's mapping, under `section` ("vehicle", "vehicles[]").
void read_vehicle(const Reader& reader, const Located& at, const Mapping& map, const std::string& section,
                  VehicleParameters& vehicle, Pose& start, int& start_line) {
  if (const auto* v = map.get("speed")) vehicle.speed = reader.number(*v);
  if (const auto* v = map.get("min_speed")) vehicle.min_speed = reader.number(*v);
  if (const auto* v = map.get("max_speed")) vehicle.max_speed = reader.number(*v);
  if (const auto* v = map.get("max_turn_rate")) vehicle.max_turn_rate = reader.number(*v);
  reader.backstop(
      at.key_line, at.key, [&] { vehicle.validate(); }, &map);
  if (const auto* s = map.get("start")) {
    const Mapping pose = reader.mapping(*s);
    reader.allow(pose, section + ".start");
    const Located* latitude = pose.get("latitude");
    const Located* longitude = pose.get("longitude");
    if (latitude || longitude) {
      // The geographic form: latitude and longitude instead of x and y.
      for (const std::string_view metric : {"x", "y"})
        if (const Located* v = pose.get(metric))
          reader.fail(
              v->key_line, v->key,
              "give x and y [m] or latitude and longitude [deg], not both (latitude/longitude on line " +
                  std::to_string((latitude ? latitude : longitude)->key_line) + ")");
      if (!latitude || !longitude)
        reader.fail(s->key_line, s->key, "a geographic start needs both latitude and longitude [deg]");
      const geo::GeoPoint point{reader.number(*latitude), reader.number(*longitude)};
      const auto local = reader.to_local(*latitude, point, range_of(section + ".start.x"));
      start.x = local[0];
      start.y = local[1];
    }
    if (const auto* v = pose.get("x")) start.x = reader.number(*v);
    if (const auto* v = pose.get("y")) start.y = reader.number(*v);
    // Wrapped to [-180°, 180°] in degrees first, where it is exact, so that any finite angle works.
    if (const auto* v = pose.get("heading_deg"))
      start.heading = degrees_to_radians(std::remainder(reader.number(*v), 360.0));
    start_line = s->key_line;
  }
}
}  // namespace

void parse_vehicle(const Reader& reader, const Located& at, VehicleParameters& vehicle, Pose& start,
                   int& start_line, std::optional<double>& altitude) {
  const Mapping map = reader.mapping(at);
  reader.allow(map, "vehicle");
  read_vehicle(reader, at, map, "vehicle", vehicle, start, start_line);
  if (const auto* v = map.get("altitude")) altitude = reader.number(*v);
}

std::vector<VehicleSpec> parse_vehicles(const Reader& reader, const Located& at,
                                        std::vector<VehicleLines>& lines,
                                        const std::optional<geo::UtcTime>& start_time) {
  const auto items = reader.list(at, "must be a list of vehicles, each a mapping of keys");
  if (items.empty()) reader.fail(at, "must list at least one vehicle (or use the one-vehicle key `vehicle`)");
  std::vector<VehicleSpec> team;
  lines.clear();
  for (std::size_t k = 0; k < items.size(); ++k) {
    const Located& item = items[k];
    const Mapping map = reader.mapping(item);
    reader.allow(map, "vehicles[]");
    VehicleSpec v;
    VehicleLines where;
    where.item = item.line;
    v.name = "vehicle-" + std::to_string(k + 1);
    if (const auto* n = map.get("name")) {
      v.name = reader.label(*n, kMaxNameLength, false, true);
      where.name = n->line;
    }
    for (std::size_t j = 0; j < team.size(); ++j)
      if (team[j].name == v.name)
        reader.fail(where.name > 0 ? where.name : item.line, item.key + ".name",
                    "must differ between vehicles: '" + v.name + "' is also the name of vehicles[" +
                        std::to_string(j) + "] (line " + std::to_string(lines[j].item) + ")");
    read_vehicle(reader, item, map, "vehicles[]", v.vehicle, v.start, where.start);
    if (const auto* s = map.get("sensor")) v.sensor = parse_sensor(reader, *s, "vehicles[].sensor");
    if (const auto* t = map.get("launch_time")) {
      // A number of seconds, or an ISO 8601 date-time (a string that is not a number).
      const bool is_time = t->node.IsScalar() && (tagged_as_string(t->node) ||
                                                  parse_number(t->node.Scalar()).kind == ScalarKind::other);
      if (is_time) {
        if (!start_time)
          reader.fail(*t,
                      "an ISO 8601 launch time needs mission.start_time, the instant of the mission "
                      "clock's zero (or give the launch time in seconds after the start)" +
                          got(t->node));
        const geo::UtcTime launch = reader.utc_time(*t);
        v.launch_time = geo::seconds_between(*start_time, launch);
        if (!range_of(t->key).contains(v.launch_time))
          reader.fail(*t, "must lie" + range_of(t->key).describe() + " s after mission.start_time, " +
                              geo::format_utc_time(*start_time) + " (got " + format_number(v.launch_time) +
                              " s)");
      } else {
        v.launch_time = reader.number(*t);
      }
      where.launch_time = t->line;
    }
    if (const auto* e = map.get("endurance")) v.endurance = reader.number(*e);
    if (const auto* a = map.get("altitude")) v.altitude = reader.number(*a);
    team.push_back(std::move(v));
    lines.push_back(where);
  }
  return team;
}

TeamSpec parse_team(const Reader& reader, const Located& at, int& separation_line) {
  const Mapping map = reader.mapping(at);
  reader.allow(map, "team");
  TeamSpec team;
  if (const auto* v = map.get("separation")) {
    team.separation = reader.number(*v);
    separation_line = v->line;
  }
  if (const auto* v = map.get("planning"))
    team.planning = reader.choice<TeamPlanning>(*v, {{"centralised", TeamPlanning::centralised},
                                                     {"decentralised", TeamPlanning::decentralised},
                                                     {"independent", TeamPlanning::independent}});
  return team;
}

void parse_comms(const Reader& reader, const Located& at, Communication& comms) {
  const Mapping map = reader.mapping(at);
  reader.allow(map, "comms");
  if (const auto* v = map.get("range")) comms.range = reader.number(*v);
  if (const auto* v = map.get("loss")) comms.loss = reader.number(*v);
  if (const auto* v = map.get("latency")) comms.latency = reader.integer(*v);
  if (const auto* v = map.get("seed")) comms.seed = reader.unsigned_integer(*v);
  if (const auto* v = map.get("plans"))
    comms.plans = reader.choice<PlanKnowledge>(*v, {{"joint", PlanKnowledge::joint},
                                                    {"last_received", PlanKnowledge::last_received},
                                                    {"none", PlanKnowledge::none}});
  reader.backstop(
      at.key_line, at.key, [&] { comms.validate(); }, &map);
}

}  // namespace castaway::detail
