#pragma once
//! The probability map over time as a CF-1.8 NetCDF file (netCDF-4/HDF5), for xarray, ncview, GDAL
//! and the search team's GIS.

#include <optional>
#include <span>
#include <string>

#include "castaway/core/mission.hpp"
#include "castaway/geo/local_frame.hpp"
#include "castaway/geo/utc_time.hpp"

namespace castaway {

//! Labels of the file (global attributes); none of them changes the data.
struct NetcdfMapInfo {
  std::string title = "castaway probability map";  //!< `title`
  std::string scenario;                            //!< the scenario's name: `scenario`
  std::string description;                         //!< the scenario's description: `comment`
  //! `history`: what made the file (a date and a command line, say); empty: "castaway <version>".
  //! The file holds no clock time of its own, so that the same mission gives the same bytes.
  std::string history;
};

//! The snapshots' beliefs as one CF-1.8 NetCDF file (netCDF-4, HDF5 format), returned as its bytes.
//!
//! Dimensions time (one per frame), y, x. `probability(time, y, x)` double, units "1": each cell's
//! probability that the target is in it given no detection so far (the snapshot's cell masses as
//! they are, not renormalised), deflated with shuffle, chunked one frame a chunk; `probability_outside
//! (time)` the mass outside the grid, so that the two sum to the belief's total over each frame.
//! `time(time)` [s]: "seconds since <start_time>" (ISO 8601, UTC, calendar "standard") when the
//! mission's start time is known, else units "s" with a long_name that says the time counts from the
//! mission's start. `step(time)`: the scan each frame follows.
//!
//! The local frame is a grid mapping `crs`: "azimuthal_equidistant" on WGS84 about its origin, with
//! the same projection as OGC WKT in `crs_wkt` (PROJ's aeqd, the same ellipsoidal map as
//! LocalFrame's GeographicLib one).
//!
//! Fixed grid (every frame's grid has the same x_min, y_min): `x(x)`, `y(y)` are the cell centres [m]
//! (projection_x/y_coordinate, axes X/Y), coordinate variables; `lat(y, x)`, `lon(y, x)` the centres'
//! latitude and longitude (LocalFrame::to_geographic), auxiliary coordinates. Global attribute
//! `grid_follows_drift` = "false".
//!
//! Moving grid (the grid follows the mean drift: frames differ in x_min or y_min): a coordinate
//! variable cannot change with time, so there is no x(x) or y(y) (GDAL would read them as a fixed
//! geotransform and misplace every frame); `x_projection(time, x)`, `y_projection(time, y)` are the
//! cell centres in the frame at each time [m] (projection_x/y_coordinate) and `lat(time, y, x)`,
//! `lon(time, y, x)` their latitude and longitude, all four auxiliary coordinates of `probability`
//! (GDAL offers lat/lon as geolocation arrays). Global attribute `grid_follows_drift` = "true".
//!
//! Throws std::invalid_argument when there are no frames, when a frame's belief has no valid grid or
//! masses of another count, or when frames differ in nx, ny or cell size; std::runtime_error when the
//! netCDF library fails. The netCDF C library is not thread-safe: call it while no other thread
//! reads or writes NetCDF (wind and current fields are read when a scenario is prepared).
[[nodiscard]] std::string probability_map_netcdf(std::span<const BeliefSnapshot> frames,
                                                 const geo::LocalFrame& frame,
                                                 const std::optional<geo::UtcTime>& start_time,
                                                 const NetcdfMapInfo& info = {});

//! The local frame as OGC WKT 1 (PROJCS, PROJECTION["Azimuthal_Equidistant"] about the origin on
//! WGS 84, metres): the `crs_wkt` of probability_map_netcdf's grid mapping.
[[nodiscard]] std::string local_frame_wkt(const geo::LocalFrame& frame);

}  // namespace castaway
