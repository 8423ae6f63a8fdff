#pragma once
//! The search on the map: GeoJSON (RFC 7946) for a GIS and KML for Google Earth, with each
//! aircraft's path and route, the datum, the no-fly zones and the smallest regions holding 50, 90
//! and 95 % of the probability at the report times (docs/outputs.md).

#include <array>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "castaway/core/mission.hpp"
#include "castaway/geo/local_frame.hpp"
#include "castaway/report/output.hpp"
#include "castaway/scenario/scenario.hpp"

namespace castaway {

//! The shares of the probability whose regions are written.
inline constexpr std::array<double, 3> kRegionLevels{0.5, 0.9, 0.95};

//! An aircraft's route as its autopilot gets it: waypoints in the local frame with the times they
//! are reached on the mission clock.
struct RouteLine {
  std::string vehicle;
  std::vector<std::array<double, 2>> points;  //!< [m]
  std::vector<double> times;                  //!< [s], one a point
  double tolerance = 0.0;                     //!< the thinning's tolerance [m]
  double deviation = 0.0;                     //!< the most the route strays from the planned path [m]
};

//! A probability map drawn as an image over the Earth (a KML GroundOverlay).
struct MapOverlay {
  double time = 0.0;  //!< [s] on the mission clock
  std::string file;   //!< the image's file name, beside the KML file
  //! Its corners: lower left, lower right, upper right, upper left (gx:LatLonQuad's order).
  std::array<geo::GeoPoint, 4> corners;
};

//! The snapshot of `result` taken at the scan of `time` [s] (scan_at_or_before); nullptr when none.
[[nodiscard]] const BeliefSnapshot* snapshot_at(const MissionResult& result, double time, double dt);

//! search.geojson: a FeatureCollection in WGS84 longitude/latitude (7 decimals, about 1 cm) with,
//! each as a Feature whose "kind" property says what it is: per aircraft its flown path
//! ("flown_path", a LineString with the altitude, and "coordTimes" (ISO 8601, when the mission has
//! a start time) and "time_s" per position) and its route ("route", the waypoints with their
//! times); the datum ("datum": the prior's mean, track, or area); the no-fly zones; and per report
//! time with a snapshot, per level, the region ("probability_region": a MultiPolygon with
//! "level", "mass" (the probability inside), "area_km2", "time_s", "time"), outer rings
//! counter-clockwise and holes clockwise. Edges longer than 500 m are split before projection, so
//! that the straight lines of longitude/latitude stay within centimetres of the local frame's.
//! Throws std::invalid_argument when the scenario has no positions on the Earth.
[[nodiscard]] std::string search_geojson(const Scenario& scenario, const MissionResult& result,
                                         std::span<const RouteLine> routes);

//! search.kml: the same features in Folders (Placemarks with TimeSpans, so that Google Earth's time
//! slider steps through the regions), and `overlays` as GroundOverlays (gx:LatLonQuad). Throws as
//! search_geojson() does.
[[nodiscard]] std::string search_kml(const Scenario& scenario, const MissionResult& result,
                                     std::span<const RouteLine> routes, std::span<const MapOverlay> overlays);

//! The geographic files of a scenario with positions on the Earth, as its `outputs` ask
//! (docs/outputs.md): search.geojson; search.kml with overlay_t<time>s.png per report time;
//! probability.nc; route_<vehicle>.plan and route_<vehicle>.waypoints per aircraft. None without
//! positions on the Earth. Throws OutputRefused when two vehicles' names give one file name.
[[nodiscard]] std::vector<std::string> geographic_output_files(const Scenario& scenario);
//! What write_geographic_outputs() wrote.
struct GeographicOutputs {
  //! For summary.json: the files, each aircraft's route (waypoints, tolerance, deviations, any
  //! no-fly zone a leg crosses) and the route check (P at the end on the routes and as planned);
  //! null when nothing was written.
  nlohmann::json summary;
  std::string report;  //!< lines for the brief report (the routes); empty when none
};
//! Stages the geographic_output_files() of `result` in `folder`, under `prefix`: the routes thinned
//! to outputs.route_tolerance around the zones that apply at each aircraft's altitude, and flown
//! through the filter in place of the plan (RouteCheck) unless the mission was interrupted.
GeographicOutputs write_geographic_outputs(OutputFolder& folder, const std::string& prefix,
                                           const Scenario& scenario, const MissionResult& result);

}  // namespace castaway
