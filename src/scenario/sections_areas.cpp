// The sections of areas: the coast (`coast:`, land from a GeoJSON file) and the no-fly zones
// (`no_fly_zones:`, each a polygon or the polygons of a GeoJSON file, with an altitude band).
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "castaway/core/area.hpp"
#include "castaway/core/parameter_error.hpp"
#include "castaway/geo/geojson.hpp"
#include "sections.hpp"

namespace castaway::detail {

namespace {

//! The polygons of the GeoJSON file named at `at` (a path relative to the folder of the scenario
//! file, or absolute), refused at `at` with the file's name and what is wrong in it.
std::vector<Polygon> read_geojson(const Reader& reader, const Located& at) {
  const std::string written = reader.string(at);
  if (written.empty()) reader.fail(at, "must name a GeoJSON file");
  if (!reader.frame())
    reader.fail(at,
                "a GeoJSON file gives longitude and latitude (RFC 7946): it needs the origin of the local "
                "frame: give geography.origin: {latitude, longitude}, or a geographic prior mean (gaussian) "
                "or position (datum_point)");
  std::filesystem::path path(written);
  if (path.is_relative()) path = std::filesystem::path(reader.source()).parent_path() / path;
  // Only a plain file: a FIFO or a device (/dev/stdin) would block or never end.
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (error || !std::filesystem::exists(status))
    reader.fail(at, written + ": cannot read file (no such file, looked for at " + path.string() + ")");
  if (!std::filesystem::is_regular_file(status))
    reader.fail(at, written + ": cannot read file (not a plain file)");
  try {
    return geo::parse_geojson_polygons(geo::read_geojson_file(path.string()), *reader.frame());
  } catch (const std::invalid_argument& e) {
    reader.fail(at, written + ": " + e.what());
  }
}

}  // namespace

CoastSpec parse_coast(const Reader& reader, const Located& at) {
  const Mapping map = reader.mapping(at);
  reader.allow(map, "coast");
  const Located* file = map.get("file");
  if (!file) reader.fail(at.key_line, at.key, "the coast needs a file: a GeoJSON file of land polygons");
  CoastSpec coast;
  coast.file = reader.string(*file);
  auto polygons = read_geojson(reader, *file);
  try {
    coast.land = std::make_shared<const Area>(std::move(polygons));
  } catch (const ParameterError& e) {
    reader.fail(*file, coast.file + ": " + e.constraint());
  }
  return coast;
}

std::vector<NoFlyZone> parse_no_fly_zones(const Reader& reader, const Located& at) {
  const auto items = reader.list(at, "must be a list of no-fly zones, each a mapping of keys");
  std::vector<NoFlyZone> zones;
  std::vector<int> name_lines;
  for (std::size_t k = 0; k < items.size(); ++k) {
    const Located& item = items[k];
    const Mapping map = reader.mapping(item);
    reader.allow(map, "no_fly_zones[]");
    NoFlyZone zone;
    zone.name = "no-fly-" + std::to_string(k + 1);
    int name_line = item.line;
    if (const auto* n = map.get("name")) {
      zone.name = reader.label(*n, kMaxNameLength, false, true);
      name_line = n->line;
    }
    for (std::size_t j = 0; j < zones.size(); ++j)
      if (zones[j].name == zone.name)
        reader.fail(name_line, item.key + ".name",
                    "must differ between no-fly zones: '" + zone.name +
                        "' is also the name of no_fly_zones[" + std::to_string(j) + "] (line " +
                        std::to_string(name_lines[j]) + ")");
    const Located* vertices = map.get("vertices");
    const Located* file = map.get("file");
    if (vertices && file) {
      const Located& later = vertices->key_line > file->key_line ? *vertices : *file;
      reader.fail(later.key_line, later.key, "give vertices or a file, not both");
    }
    if (!vertices && !file)
      reader.fail(item.key_line, item.key,
                  "a no-fly zone needs its footprint: vertices: [[x, y], ...] or a GeoJSON file");
    std::vector<Polygon> polygons;
    const Located& footprint = vertices ? *vertices : *file;
    if (vertices) {
      const std::string constraint = "must be a list of at least 3 vertices [[x, y], ...]";
      const auto points = reader.list(*vertices, constraint);
      if (points.size() < 3)
        reader.fail(*vertices, constraint + " (got " + std::to_string(points.size()) + ")");
      if (points.size() > Polygon::kMaxVertices)
        reader.fail(*vertices, "must have at most " + std::to_string(Polygon::kMaxVertices) +
                                   " vertices (got " + std::to_string(points.size()) + ")");
      Polygon polygon;
      for (const auto& p : points) polygon.outer.push_back(reader.position(p));
      polygons.push_back(std::move(polygon));
    } else {
      polygons = read_geojson(reader, *file);
    }
    try {
      zone.area = Area(std::move(polygons));
    } catch (const ParameterError& e) {
      reader.fail(footprint, (file ? reader.string(*file) + ": " : std::string()) + e.constraint());
    }
    const Located* floor = map.get("floor");
    const Located* ceiling = map.get("ceiling");
    if (floor) zone.floor = reader.number(*floor);
    if (ceiling) zone.ceiling = reader.number(*ceiling);
    if (!(zone.floor <= zone.ceiling))
      reader.fail(*ceiling, "must be at least the floor, " + format_number(zone.floor) + " m (got " +
                                format_number(zone.ceiling) + " m)");
    reader.backstop(
        item.key_line, item.key, [&] { zone.validate(); }, &map);
    zones.push_back(std::move(zone));
    name_lines.push_back(name_line);
  }
  return zones;
}

}  // namespace castaway::detail
