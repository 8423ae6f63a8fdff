#include "castaway/geo/geojson.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "../core/checks.hpp"
#include "castaway/core/parameter_error.hpp"

namespace castaway::geo {

namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument(where.empty() ? what : where + ": " + what);
}

std::string joined(const std::string& where, const std::string& more) {
  return where.empty() ? more : where + ", " + more;
}

//! Refuses nesting deeper than kMaxGeoJsonDepth before the parser sees it (outside strings).
void check_depth(std::string_view text) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxGeoJsonDepth)
        fail("", "nested deeper than " + std::to_string(kMaxGeoJsonDepth) + " levels at byte " +
                     std::to_string(k) + ": not a GeoJSON of polygons");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

std::string position_text(const json& p) {
  std::string text = p.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

std::array<double, 2> read_position(const json& p, const std::string& where, const LocalFrame& frame) {
  if (!p.is_array() || p.size() < 2 || p.size() > 3)
    fail(where, "must be a position [longitude, latitude] (got " + position_text(p) + ")");
  for (const json& v : p)
    if (!v.is_number())
      fail(where, "must be a position of numbers [longitude, latitude] (got " + position_text(p) + ")");
  const double longitude = p[0].get<double>(), latitude = p[1].get<double>();
  if (!std::isfinite(longitude) || !std::isfinite(latitude))
    fail(where, "must be finite (got " + position_text(p) + ")");
  if (!(std::abs(latitude) <= 90.0))
    fail(where, "latitude " + detail::format_value(latitude) +
                    " lies beyond ±90° (positions are [longitude, latitude], RFC 7946)");
  if (!(std::abs(longitude) <= 180.0))
    fail(where, "longitude " + detail::format_value(longitude) +
                    " lies beyond ±180° (positions are [longitude, latitude], RFC 7946)");
  return frame.to_local({latitude, longitude});
}

std::vector<std::array<double, 2>> read_ring(const json& ring, const std::string& where,
                                             const LocalFrame& frame) {
  if (!ring.is_array()) fail(where, "must be a list of positions");
  if (ring.size() < 4)
    fail(where, "must have at least 4 positions, the first repeated at the end (got " +
                    std::to_string(ring.size()) + ")");
  if (ring.front() != ring.back())
    fail(where, "does not close: its last position " + position_text(ring.back()) +
                    " differs from its first " + position_text(ring.front()) +
                    " (RFC 7946: a ring ends where it begins)");
  std::vector<std::array<double, 2>> vertices;
  vertices.reserve(ring.size() - 1);
  for (std::size_t k = 0; k + 1 < ring.size(); ++k)
    vertices.push_back(read_position(ring[k], joined(where, "position " + std::to_string(k)), frame));
  return vertices;
}

Polygon read_polygon(const json& rings, const std::string& where, const LocalFrame& frame) {
  if (!rings.is_array() || rings.empty()) fail(where, "a Polygon's coordinates must be a list of rings");
  Polygon polygon;
  for (std::size_t r = 0; r < rings.size(); ++r) {
    auto ring = read_ring(rings[r], joined(where, "ring " + std::to_string(r)), frame);
    if (r == 0)
      polygon.outer = std::move(ring);
    else
      polygon.holes.push_back(std::move(ring));
  }
  try {
    polygon.validate();
  } catch (const ParameterError& e) {
    // The hole's index is its ring's less one.
    fail(where, (e.field() == "Polygon.outer" ? "ring 0 (the outer ring): " : "") + e.constraint());
  }
  return polygon;
}

void read_geometry(const json& g, const std::string& where, const LocalFrame& frame,
                   std::vector<Polygon>& out) {
  if (g.is_null()) return;
  if (!g.is_object() || !g.contains("type") || !g["type"].is_string())
    fail(where, "a geometry must be an object with a \"type\"");
  const std::string type = g["type"].get<std::string>();
  if (type == "GeometryCollection") {
    if (!g.contains("geometries") || !g["geometries"].is_array())
      fail(where, "a GeometryCollection needs a list of \"geometries\"");
    for (std::size_t k = 0; k < g["geometries"].size(); ++k)
      read_geometry(g["geometries"][k], joined(where, "geometry " + std::to_string(k)), frame, out);
    return;
  }
  if (type != "Polygon" && type != "MultiPolygon")
    fail(where,
         "a " + type + " is not an area: land and no-fly zones are Polygon or MultiPolygon geometries");
  if (!g.contains("coordinates")) fail(where, "a " + type + " needs \"coordinates\"");
  const json& c = g["coordinates"];
  if (type == "Polygon") {
    out.push_back(read_polygon(c, where, frame));
    return;
  }
  if (!c.is_array()) fail(where, "a MultiPolygon's coordinates must be a list of polygons");
  for (std::size_t k = 0; k < c.size(); ++k)
    out.push_back(read_polygon(c[k], joined(where, "polygon " + std::to_string(k)), frame));
}

void read_object(const json& o, const std::string& where, const LocalFrame& frame,
                 std::vector<Polygon>& out) {
  if (!o.is_object() || !o.contains("type") || !o["type"].is_string())
    fail(where, "a GeoJSON object must be an object with a \"type\"");
  const std::string type = o["type"].get<std::string>();
  if (type == "FeatureCollection") {
    if (!o.contains("features") || !o["features"].is_array())
      fail(where, "a FeatureCollection needs a list of \"features\"");
    for (std::size_t k = 0; k < o["features"].size(); ++k)
      read_object(o["features"][k], joined(where, "feature " + std::to_string(k)), frame, out);
    return;
  }
  if (type == "Feature") {
    if (!o.contains("geometry")) fail(where, "a Feature needs a \"geometry\" (null for none)");
    read_geometry(o["geometry"], where, frame, out);
    return;
  }
  read_geometry(o, where, frame, out);
}

}  // namespace

std::vector<Polygon> parse_geojson_polygons(std::string_view text, const LocalFrame& frame) {
  check_depth(text);
  json document;
  try {
    document = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    fail("", "not JSON: syntax error at byte " + std::to_string(e.byte));
  }
  std::vector<Polygon> polygons;
  read_object(document, "", frame, polygons);
  if (polygons.empty()) fail("", "holds no Polygon or MultiPolygon");
  return polygons;
}

std::string read_geojson_file(const std::string& path) {
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored)) fail("", "cannot read file: it is a folder");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("", "cannot read file");
  // In chunks, stopping one past the limit whatever the file is (/dev/zero never ends).
  std::string text;
  std::string chunk(std::size_t{1} << 16, '\0');
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxGeoJsonBytes)
      fail("",
           "is larger than " + std::to_string(kMaxGeoJsonBytes >> 20) + " MiB: not a GeoJSON of polygons");
  }
  if (in.bad()) fail("", "cannot read file");
  return text;
}

}  // namespace castaway::geo
