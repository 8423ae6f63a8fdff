#include "castaway/report/geo_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <variant>

#include "castaway/core/prior.hpp"
#include "castaway/core/regions.hpp"
#include "castaway/report/netcdf_map.hpp"
#include "castaway/report/overlay.hpp"
#include "castaway/report/report.hpp"
#include "castaway/report/routes.hpp"

namespace castaway {
namespace {

using json = nlohmann::ordered_json;
using Local = std::array<double, 2>;

//! Longest edge projected as one straight line of longitude/latitude [m].
constexpr double kLongestEdge = 500.0;

//! A ring of the map, closed (its first position repeated at the end).
using Ring = std::vector<geo::GeoPoint>;

//! One thing on the map, as both formats write it.
struct Feature {
  enum class Shape { point, line, polygons };
  std::string kind;  // flown_path, route, datum, no_fly_zone, probability_region
  std::string name;
  Shape shape = Shape::point;
  std::vector<geo::GeoPoint> points;        // a point (one) or a line
  std::vector<std::vector<Ring>> polygons;  // each: its outer ring, then its holes
  std::optional<double> altitude;           // [m] of every position
  json properties = json::object();
  std::optional<double> begin, end;  // [s] on the mission clock: when it holds (KML TimeSpan)
  std::string style;                 // KML style
};

//! `ring` (vertices once) projected and closed, counter-clockwise or clockwise as asked, its edges
//! split to at most kLongestEdge.
Ring projected_ring(const geo::LocalFrame& frame, std::vector<Local> ring, bool counter_clockwise) {
  if ((polygon_area(ring) > 0.0) != counter_clockwise) std::reverse(ring.begin(), ring.end());
  Ring out;
  for (std::size_t k = 0; k < ring.size(); ++k) {
    const Local& a = ring[k];
    const Local& b = ring[(k + 1) % ring.size()];
    const double length = std::hypot(b[0] - a[0], b[1] - a[1]);
    const int pieces = std::max(1, static_cast<int>(std::ceil(length / kLongestEdge)));
    for (int p = 0; p < pieces; ++p) {
      const double f = static_cast<double>(p) / pieces;
      out.push_back(frame.to_geographic({a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])}));
    }
  }
  out.push_back(out.front());
  return out;
}

std::vector<Ring> projected_polygon(const geo::LocalFrame& frame, const Polygon& polygon) {
  std::vector<Ring> rings{projected_ring(frame, polygon.outer, true)};
  for (const auto& hole : polygon.holes) rings.push_back(projected_ring(frame, hole, false));
  return rings;
}

std::vector<Local> rectangle(Local min, Local max) {
  return {{min[0], min[1]}, {max[0], min[1]}, {max[0], max[1]}, {min[0], max[1]}};
}

std::string iso_time(const Scenario& scenario, double t) {
  return scenario.start_time ? geo::format_utc_time({scenario.start_time->seconds + t}) : std::string{};
}

//! The mission time `t` [s] as properties: "time_s", and "time" (ISO 8601) with a start time.
void add_time(json& properties, const Scenario& scenario, double t) {
  properties["time_s"] = t;
  if (scenario.start_time) properties["time"] = iso_time(scenario, t);
}

//! A timed line: "time_s" and, with a start time, "coordTimes" (the convention of Mapbox's
//! togeojson and of GPX converters) per position.
void add_times(json& properties, const Scenario& scenario, const std::vector<double>& times) {
  properties["time_s"] = times;
  if (!scenario.start_time) return;
  json iso = json::array();
  for (const double t : times) iso.push_back(iso_time(scenario, t));
  properties["coordTimes"] = std::move(iso);
}

std::vector<Feature> datum_features(const Scenario& scenario, const geo::LocalFrame& frame) {
  std::vector<Feature> out;
  const auto datum = [&](Feature::Shape shape) -> Feature& {
    Feature& f = out.emplace_back();
    f.kind = "datum";
    f.name = "datum";
    f.shape = shape;
    f.style = "datum";
    if (scenario.prior_time) f.properties["time"] = geo::format_utc_time(*scenario.prior_time);
    return f;
  };
  std::visit(
      [&](const auto& prior) {
        using P = std::decay_t<decltype(prior)>;
        if constexpr (std::is_same_v<P, GaussianPrior>) {
          Feature& f = datum(Feature::Shape::point);
          f.points.push_back(frame.to_geographic(prior.mean));
          f.properties["prior"] = "gaussian";
          f.properties["sd_east_m"] = std::sqrt(prior.covariance[0]);
          f.properties["sd_north_m"] = std::sqrt(prior.covariance[2]);
        } else if constexpr (std::is_same_v<P, GaussianMixturePrior>) {
          double weights = 0.0;
          for (const auto& c : prior.components) weights += c.weight;
          for (std::size_t k = 0; k < prior.components.size(); ++k) {
            Feature& f = datum(Feature::Shape::point);
            f.name = "datum " + std::to_string(k + 1);
            f.points.push_back(frame.to_geographic(prior.components[k].gaussian.mean));
            f.properties["prior"] = "gaussian_mixture";
            f.properties["weight"] = prior.components[k].weight / weights;
            f.properties["sd_east_m"] = std::sqrt(prior.components[k].gaussian.covariance[0]);
            f.properties["sd_north_m"] = std::sqrt(prior.components[k].gaussian.covariance[2]);
          }
        } else if constexpr (std::is_same_v<P, RectanglePrior>) {
          Feature& f = datum(Feature::Shape::polygons);
          f.polygons.push_back({projected_ring(frame, rectangle(prior.min, prior.max), true)});
          f.properties["prior"] = "uniform_rectangle";
        } else if constexpr (std::is_same_v<P, PolygonPrior>) {
          Feature& f = datum(Feature::Shape::polygons);
          f.polygons.push_back({projected_ring(frame, prior.vertices, true)});
          f.properties["prior"] = "uniform_polygon";
        } else {
          Feature& f = datum(Feature::Shape::line);
          for (const auto& w : prior.waypoints) f.points.push_back(frame.to_geographic(w));
          f.properties["prior"] = "datum_line";
          f.properties["cross_track_sd_m"] = prior.cross_track_sd;
          f.properties["along_track_sd_m"] = prior.along_sd();
        }
      },
      scenario.prior);
  return out;
}

std::vector<Feature> search_features(const Scenario& scenario, const MissionResult& result,
                                     std::span<const RouteLine> routes) {
  if (!scenario.geographic())
    throw std::invalid_argument("the scenario " + printable(scenario.name) +
                                " has no positions on the Earth (no geography.origin and no geographic "
                                "prior): its map files would have no true coordinates");
  const geo::LocalFrame frame(*scenario.origin);
  std::vector<Feature> out = datum_features(scenario, frame);
  const auto team = team_of(scenario);
  const double dt = scenario.dt;
  for (std::size_t s = 0; s < result.tracks.size(); ++s) {
    const Track& track = result.tracks[s];
    const auto first = std::find(track.scanned.begin(), track.scanned.end(), true);
    if (first == track.scanned.end()) continue;
    const auto begin = static_cast<std::size_t>(first - track.scanned.begin());  // the pose at launch
    std::size_t end = track.scanned.size();  // the last pose flown to, inclusive
    while (!track.scanned[end - 1]) --end;
    Feature& f = out.emplace_back();
    f.kind = "flown_path";
    f.name = track.searcher + " flown";
    f.shape = Feature::Shape::line;
    f.style = "path" + std::to_string(s % 6);
    if (s < team.size()) f.altitude = altitude_of(scenario, team[s]);
    std::vector<double> times;
    for (std::size_t k = begin; k <= end; ++k) {
      f.points.push_back(frame.to_geographic({track.poses[k].x, track.poses[k].y}));
      times.push_back(static_cast<double>(k) * dt);
    }
    f.properties["vehicle"] = track.searcher;
    f.properties["probability_of_detection"] = track.detected_total();
    add_times(f.properties, scenario, times);
    f.begin = times.front();
    f.end = times.back();
  }
  for (std::size_t r = 0; r < routes.size(); ++r) {
    const RouteLine& route = routes[r];
    if (route.points.size() != route.times.size())
      throw std::invalid_argument("route of " + printable(route.vehicle) + ": " +
                                  std::to_string(route.points.size()) + " waypoints but " +
                                  std::to_string(route.times.size()) + " times");
    if (route.points.empty()) continue;
    Feature& f = out.emplace_back();
    f.kind = "route";
    f.name = route.vehicle + " route";
    f.shape = Feature::Shape::line;
    f.style = "route";
    for (std::size_t s = 0; s < team.size(); ++s)
      if (team[s].name == route.vehicle) f.altitude = altitude_of(scenario, team[s]);
    for (const auto& p : route.points) f.points.push_back(frame.to_geographic(p));
    f.properties["vehicle"] = route.vehicle;
    f.properties["waypoints"] = route.points.size();
    f.properties["tolerance_m"] = route.tolerance;
    f.properties["deviation_m"] = route.deviation;
    add_times(f.properties, scenario, route.times);
    f.begin = route.times.front();
    f.end = route.times.back();
  }
  for (const auto& zone : scenario.no_fly) {
    Feature& f = out.emplace_back();
    f.kind = "no_fly_zone";
    f.name = zone.name;
    f.shape = Feature::Shape::polygons;
    f.style = "no_fly";
    for (const auto& p : zone.area.polygons()) f.polygons.push_back(projected_polygon(frame, p));
    f.properties["floor_m"] = std::isfinite(zone.floor) ? json(zone.floor) : json(nullptr);
    f.properties["ceiling_m"] = std::isfinite(zone.ceiling) ? json(zone.ceiling) : json(nullptr);
  }
  // The regions at the report times: each holds until the next report time.
  for (std::size_t k = 0; k < scenario.report_times.size(); ++k) {
    const double t = scenario.report_times[k];
    const BeliefSnapshot* snapshot = snapshot_at(result, t, dt);
    if (!snapshot) continue;
    for (const ProbabilityRegion& region : probability_regions(snapshot->belief, kRegionLevels)) {
      const double level = region.level;
      Feature& f = out.emplace_back();
      f.kind = "probability_region";
      char name[64];
      std::snprintf(name, sizeof name, "%g %% at %s s", 100.0 * level, time_label(snapshot->time).c_str());
      f.name = name;
      f.shape = Feature::Shape::polygons;
      f.style = "region" + std::to_string(static_cast<int>(std::lround(100.0 * level)));
      for (const auto& p : region.polygons) f.polygons.push_back(projected_polygon(frame, p));
      f.properties["level"] = level;
      f.properties["mass"] = region.mass;
      f.properties["cells"] = region.cells;
      f.properties["area_km2"] = region.area * 1e-6;
      add_time(f.properties, scenario, snapshot->time);
      f.begin = snapshot->time;
      if (k + 1 < scenario.report_times.size()) f.end = scenario.report_times[k + 1];
    }
  }
  return out;
}

// GeoJSON ------------------------------------------------------------------------------------------

//! A position [longitude, latitude(, altitude)], rounded to 1e-7 degrees (about 1 cm).
json position(const geo::GeoPoint& p, const std::optional<double>& altitude) {
  const auto round7 = [](double v) { return std::round(v * 1e7) / 1e7; };
  json pos = json::array({round7(p.longitude), round7(p.latitude)});
  if (altitude) pos.push_back(*altitude);
  return pos;
}

json geometry(const Feature& f) {
  json g = json::object();
  if (f.shape == Feature::Shape::point) {
    g["type"] = "Point";
    g["coordinates"] = position(f.points.front(), f.altitude);
  } else if (f.shape == Feature::Shape::line) {
    g["type"] = "LineString";
    json coordinates = json::array();
    for (const auto& p : f.points) coordinates.push_back(position(p, f.altitude));
    g["coordinates"] = std::move(coordinates);
  } else {
    g["type"] = "MultiPolygon";
    json polygons = json::array();
    for (const auto& polygon : f.polygons) {
      json rings = json::array();
      for (const auto& ring : polygon) {
        json positions = json::array();
        for (const auto& p : ring) positions.push_back(position(p, std::nullopt));
        rings.push_back(std::move(positions));
      }
      polygons.push_back(std::move(rings));
    }
    g["coordinates"] = std::move(polygons);
  }
  return g;
}

// KML ----------------------------------------------------------------------------------------------

//! Text as XML character data: markup escaped, and characters XML 1.0 cannot hold (C0 controls but
//! tab and line breaks) written as \xNN.
std::string xml(std::string_view text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') {
          char hex[8];
          std::snprintf(hex, sizeof hex, "\\x%02X", static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += hex;
        } else {
          out += c;
        }
    }
  }
  return out;
}

std::string kml_coordinates(const std::vector<geo::GeoPoint>& points, const std::optional<double>& altitude) {
  std::string out;
  char buffer[96];
  for (const auto& p : points) {
    if (altitude) {
      std::snprintf(buffer, sizeof buffer, "%.7f,%.7f,%.1f ", p.longitude, p.latitude, *altitude);
    } else {
      std::snprintf(buffer, sizeof buffer, "%.7f,%.7f ", p.longitude, p.latitude);
    }
    out += buffer;
  }
  if (!out.empty()) out.pop_back();
  return out;
}

std::string kml_time_span(const Scenario& scenario, const std::optional<double>& begin,
                          const std::optional<double>& end) {
  if (!scenario.start_time || !begin) return {};
  std::string out = "<TimeSpan><begin>" + iso_time(scenario, *begin) + "</begin>";
  if (end) out += "<end>" + iso_time(scenario, *end) + "</end>";
  return out + "</TimeSpan>";
}

std::string kml_value(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_null()) return "none";
  return v.dump();
}

std::string kml_placemark(const Scenario& scenario, const Feature& f) {
  std::string out = "<Placemark><name>" + xml(f.name) + "</name>";
  out += kml_time_span(scenario, f.begin, f.end);
  out += "<styleUrl>#" + f.style + "</styleUrl><ExtendedData>";
  out += "<Data name=\"kind\"><value>" + xml(f.kind) + "</value></Data>";
  for (const auto& [key, value] : f.properties.items())
    if (!value.is_array())
      out += "<Data name=\"" + xml(key) + "\"><value>" + xml(kml_value(value)) + "</value></Data>";
  out += "</ExtendedData>";
  const std::string altitude_mode =
      f.altitude ? "<altitudeMode>absolute</altitudeMode>" : "<altitudeMode>clampToGround</altitudeMode>";
  if (f.shape == Feature::Shape::point) {
    out += "<Point>" + altitude_mode + "<coordinates>" + kml_coordinates(f.points, f.altitude) +
           "</coordinates></Point>";
  } else if (f.shape == Feature::Shape::line) {
    out += "<LineString>" + altitude_mode + "<coordinates>" + kml_coordinates(f.points, f.altitude) +
           "</coordinates></LineString>";
  } else {
    out += "<MultiGeometry>";
    for (const auto& polygon : f.polygons) {
      out += "<Polygon>" + altitude_mode;
      for (std::size_t r = 0; r < polygon.size(); ++r) {
        const char* boundary = r == 0 ? "outerBoundaryIs" : "innerBoundaryIs";
        out += std::string("<") + boundary + "><LinearRing><coordinates>" +
               kml_coordinates(polygon[r], std::nullopt) + "</coordinates></LinearRing></" + boundary + ">";
      }
      out += "</Polygon>";
    }
    out += "</MultiGeometry>";
  }
  return out + "</Placemark>\n";
}

//! KML colours are aabbggrr.
std::string kml_styles() {
  static constexpr const char* kPathColours[6] = {"ff0000ff", "ffff8000", "ff00a000",
                                                  "ffc000c0", "ff00c0ff", "ff808000"};
  std::string out;
  for (int s = 0; s < 6; ++s)
    out += "<Style id=\"path" + std::to_string(s) + "\"><LineStyle><color>" + kPathColours[s] +
           "</color><width>2</width></LineStyle></Style>\n";
  out +=
      "<Style id=\"route\"><LineStyle><color>ff000000</color><width>1.5</width></LineStyle></Style>\n"
      "<Style id=\"datum\"><IconStyle><color>ff00ffff</color></IconStyle><LineStyle><color>ff00ffff</color>"
      "<width>2</width></LineStyle><PolyStyle><color>4000ffff</color></PolyStyle></Style>\n"
      "<Style id=\"no_fly\"><LineStyle><color>ff0000ff</color><width>2</width></LineStyle><PolyStyle>"
      "<color>400000ff</color></PolyStyle></Style>\n"
      "<Style id=\"region50\"><LineStyle><color>ff0000ff</color><width>2</width></LineStyle><PolyStyle>"
      "<fill>0</fill></PolyStyle></Style>\n"
      "<Style id=\"region90\"><LineStyle><color>ffff66ff</color><width>2</width></LineStyle><PolyStyle>"
      "<fill>0</fill></PolyStyle></Style>\n"
      "<Style id=\"region95\"><LineStyle><color>ffffff66</color><width>2</width></LineStyle><PolyStyle>"
      "<fill>0</fill></PolyStyle></Style>\n";
  return out;
}

//! "overlay_t0600s.png".
std::string overlay_file(double time, double dt) { return scan_image_name("overlay", time, dt); }

}  // namespace

std::vector<std::string> geographic_output_files(const Scenario& scenario) {
  std::vector<std::string> files;
  if (!scenario.geographic()) return files;
  const OutputSpec& o = scenario.outputs;
  if (o.geojson) files.emplace_back("search.geojson");
  if (o.kml) {
    files.emplace_back("search.kml");
    for (const double t : scenario.report_times) files.push_back(overlay_file(t, scenario.dt));
  }
  if (o.netcdf) files.emplace_back("probability.nc");
  if (o.routes) {
    std::vector<std::string> names;
    for (const auto& v : team_of(scenario)) names.push_back(v.name);
    check_distinct_output_names(names, "vehicle");
    for (const auto& name : names) {
      files.push_back("route_" + output_name(name) + ".plan");
      files.push_back("route_" + output_name(name) + ".waypoints");
    }
  }
  return files;
}

GeographicOutputs write_geographic_outputs(OutputFolder& folder, const std::string& prefix,
                                           const Scenario& scenario, const MissionResult& result) {
  GeographicOutputs written;
  if (!scenario.geographic() || !scenario.outputs.any()) return written;
  const OutputSpec& o = scenario.outputs;
  const geo::LocalFrame frame(*scenario.origin);
  written.summary = nlohmann::json::object();
  std::vector<std::string> files;  // as written: an interrupted search has no map after its last scan
  const auto write = [&](const std::string& name, const std::string& content) {
    folder.write(prefix + name, content);
    files.push_back(name);
  };
  std::vector<RouteLine> lines;
  if (o.routes) {
    // The routes of the problem as flown: its searchers' altitudes and the zones that apply there.
    const PreparedScenario prepared = prepare(scenario);
    const SearchProblem& problem = prepared.problem;
    std::vector<Route> routes;
    nlohmann::json vehicles = nlohmann::json::array();
    std::string report = "routes     ";
    for (std::size_t s = 0; s < result.tracks.size() && s < problem.searchers.size(); ++s) {
      const Searcher& aircraft = problem.searchers[s];
      Route route = thin_track(result.tracks[s], scenario.dt, RouteOptions{o.route_tolerance}, problem.no_fly,
                               aircraft.altitude);
      const NoFlyZone* crossed = route_zone_crossing(route, problem.no_fly, aircraft.altitude);
      nlohmann::json v = {
          {"vehicle", route.searcher},
          {"waypoints", route.waypoints.size()},
          {"planned_positions", route.planned_positions},
          {"tolerance_m", route.tolerance},
          {"deviation_m", route.deviation},
          {"timed_deviation_m", route.timed_deviation},
          {"crosses_no_fly_zone", crossed ? nlohmann::json(crossed->name) : nlohmann::json(nullptr)}};
      if (route.waypoints.size() >= 2) {
        const std::string name = "route_" + output_name(route.searcher);
        write(name + ".plan", qgc_plan(route, aircraft, frame, problem.no_fly));
        write(name + ".waypoints", waypoint_list(route, aircraft, frame));
        v["files"] = {name + ".plan", name + ".waypoints"};
      }
      vehicles.push_back(std::move(v));
      char line[256];
      std::snprintf(line, sizeof line, "%s%s %zu waypoints (of %zu positions, within %.1f m)",
                    s == 0 ? "" : "; ", printable(route.searcher).c_str(), route.waypoints.size(),
                    route.planned_positions, route.timed_deviation);
      report += line;
      RouteLine& l = lines.emplace_back();
      l.vehicle = route.searcher;
      l.tolerance = route.tolerance;
      l.deviation = route.timed_deviation;
      for (const Waypoint& w : route.waypoints) {
        l.points.push_back({w.x, w.y});
        l.times.push_back(w.time);
      }
      routes.push_back(std::move(route));
    }
    written.summary["routes"] = std::move(vehicles);
    if (!result.interrupted) {
      // What flying the routes instead of the planned tracks costs (one more pass of the filter).
      const RouteCheck check = check_routes(problem, result, routes);
      written.summary["route_check"] = {
          {"planned_pod", check.planned_pod}, {"route_pod", check.route_pod}, {"loss", check.loss()}};
      char line[160];
      std::snprintf(line, sizeof line, "\n           P at the end %.5f on the routes, %.5f planned (%+.5f)",
                    check.route_pod, check.planned_pod, -check.loss());
      report += line;
    }
    written.report += report + "\n";
  }
  if (o.geojson) write("search.geojson", search_geojson(scenario, result, lines));
  if (o.kml) {
    std::vector<MapOverlay> overlays;
    for (const double t : scenario.report_times) {
      const BeliefSnapshot* snapshot = snapshot_at(result, t, scenario.dt);
      if (!snapshot) continue;
      MapOverlay& overlay = overlays.emplace_back();
      overlay.time = snapshot->time;
      overlay.file = overlay_file(t, scenario.dt);
      overlay.corners = grid_corners(snapshot->belief.grid(), frame);  // the grid's own at that time
      write(overlay.file, probability_overlay_png(snapshot->belief));
    }
    write("search.kml", search_kml(scenario, result, lines, overlays));
  }
  if (o.netcdf && !result.snapshots.empty()) {
    NetcdfMapInfo info;
    info.scenario = scenario.name;
    info.description = scenario.description;
    write("probability.nc", probability_map_netcdf(result.snapshots, frame, scenario.start_time, info));
  }
  written.summary["files"] = files;
  return written;
}

const BeliefSnapshot* snapshot_at(const MissionResult& result, double time, double dt) {
  const long long step = scan_at_or_before(time, dt);
  for (const auto& s : result.snapshots)
    if (s.step == step) return &s;
  return nullptr;
}

std::string search_geojson(const Scenario& scenario, const MissionResult& result,
                           std::span<const RouteLine> routes) {
  json features = json::array();
  for (const Feature& f : search_features(scenario, result, routes)) {
    json properties = f.properties;
    properties["kind"] = f.kind;
    properties["name"] = f.name;
    features.push_back(
        {{"type", "Feature"}, {"geometry", geometry(f)}, {"properties", std::move(properties)}});
  }
  json collection = {
      {"type", "FeatureCollection"}, {"name", scenario.name}, {"features", std::move(features)}};
  return collection.dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
}

std::string search_kml(const Scenario& scenario, const MissionResult& result,
                       std::span<const RouteLine> routes, std::span<const MapOverlay> overlays) {
  const std::vector<Feature> features = search_features(scenario, result, routes);
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<kml xmlns=\"http://www.opengis.net/kml/2.2\" xmlns:gx=\"http://www.google.com/kml/ext/2.2\">\n"
      "<Document><name>" +
      xml(scenario.name) + "</name>\n";
  if (!scenario.description.empty()) out += "<description>" + xml(scenario.description) + "</description>\n";
  out += kml_styles();
  const std::pair<const char*, const char*> folders[] = {{"Datum", "datum"},
                                                         {"Aircraft", "flown_path"},
                                                         {"Routes", "route"},
                                                         {"No-fly zones", "no_fly_zone"},
                                                         {"Probability regions", "probability_region"}};
  for (const auto& [title, kind] : folders) {
    std::string placemarks;
    for (const Feature& f : features)
      if (f.kind == kind) placemarks += kml_placemark(scenario, f);
    if (!placemarks.empty())
      out += std::string("<Folder><name>") + title + "</name>\n" + placemarks + "</Folder>\n";
  }
  if (!overlays.empty()) {
    out += "<Folder><name>Probability map</name>\n";
    for (std::size_t k = 0; k < overlays.size(); ++k) {
      const MapOverlay& o = overlays[k];
      out += "<GroundOverlay><name>probability at " + xml(time_label(o.time)) + " s</name>";
      out +=
          kml_time_span(scenario, o.time,
                        k + 1 < overlays.size() ? std::optional<double>(overlays[k + 1].time) : std::nullopt);
      out += "<color>b0ffffff</color><Icon><href>" + xml(o.file) +
             "</href></Icon><gx:LatLonQuad><coordinates>" +
             kml_coordinates({o.corners.begin(), o.corners.end()}, std::nullopt) +
             "</coordinates></gx:LatLonQuad></GroundOverlay>\n";
    }
    out += "</Folder>\n";
  }
  return out + "</Document>\n</kml>\n";
}

}  // namespace castaway
