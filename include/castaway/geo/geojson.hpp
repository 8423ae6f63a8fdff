#pragma once
//! Polygons read from GeoJSON (RFC 7946) into the local metric frame: the land of a coast, the
//! footprint of a no-fly zone.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "castaway/core/area.hpp"
#include "castaway/geo/local_frame.hpp"

namespace castaway::geo {

//! Largest GeoJSON file read [bytes]: a coastline of 10^6 positions.
inline constexpr std::size_t kMaxGeoJsonBytes = std::size_t{64} << 20;
//! Deepest nesting of arrays and objects read: a FeatureCollection of MultiPolygons needs 7.
inline constexpr int kMaxGeoJsonDepth = 32;

//! The Polygon and MultiPolygon geometries of a GeoJSON text: a FeatureCollection, a Feature, a
//! GeometryCollection or a bare geometry (features with a null geometry are skipped). Positions are
//! [longitude, latitude] in WGS84 degrees (a third number, the height, is ignored), projected by
//! `frame`; each ring is a closed list of at least 4 positions, the first repeated at the end (it is
//! dropped), the first ring the outer boundary and the others its holes. Each polygon is validated
//! (Polygon::validate). Throws std::invalid_argument locating what is wrong ("feature 2, polygon 0,
//! ring 1: does not close: ...") for a syntax error, nesting beyond kMaxGeoJsonDepth, a geometry
//! that is not an area (Point, LineString, ...), a ring that does not close or has fewer than 4
//! positions, a position that is not 2 or 3 finite numbers, a latitude beyond ±90 or longitude
//! beyond ±180, or no polygon at all.
[[nodiscard]] std::vector<Polygon> parse_geojson_polygons(std::string_view text, const LocalFrame& frame);

//! The text of the GeoJSON file at `path`; throws std::invalid_argument ("cannot read file", "is a
//! folder", larger than kMaxGeoJsonBytes).
[[nodiscard]] std::string read_geojson_file(const std::string& path);

}  // namespace castaway::geo
