// Polygons read from GeoJSON (RFC 7946) into the local frame: the object forms, holes and
// MultiPolygons, and each refusal located at its feature, polygon and ring.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "castaway/geo/geojson.hpp"
#include "castaway/geo/local_frame.hpp"

namespace geojson_test {

using castaway::Polygon;
using castaway::geo::LocalFrame;
using castaway::geo::parse_geojson_polygons;

const LocalFrame kFrame({61.0, 4.0});

const std::string kSquare = "[[4.0, 61.0], [4.1, 61.0], [4.1, 61.05], [4.0, 61.05], [4.0, 61.0]]";
const std::string kHole = "[[4.02, 61.01], [4.04, 61.01], [4.04, 61.02], [4.02, 61.01]]";

std::string error_of(const std::string& text) {
  try {
    (void)parse_geojson_polygons(text, kFrame);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace geojson_test

using namespace geojson_test;

TEST(GeoJson, ReadsFeatureCollectionsFeaturesAndBareGeometriesIntoTheLocalFrame) {
  const auto bare =
      parse_geojson_polygons(R"({"type": "Polygon", "coordinates": [)" + kSquare + "]}", kFrame);
  ASSERT_EQ(bare.size(), 1u);
  ASSERT_EQ(bare[0].outer.size(), 4u);  // the closing position dropped
  EXPECT_NEAR(bare[0].outer[0][0], 0.0, 1e-6);
  EXPECT_NEAR(bare[0].outer[0][1], 0.0, 1e-6);
  EXPECT_NEAR(bare[0].outer[1][0], kFrame.to_local({61.0, 4.1})[0], 1e-9);
  EXPECT_GT(bare[0].outer[2][1], 5000.0);  // 0.05° of latitude north: about 5.6 km
  const std::string collection = R"({"type": "FeatureCollection", "features": [
    {"type": "Feature", "properties": {"name": "a"}, "geometry": {"type": "Polygon", "coordinates": [)" +
                                 kSquare + ", " + kHole + R"(]}},
    {"type": "Feature", "properties": {}, "geometry": null},
    {"type": "Feature", "geometry": {"type": "MultiPolygon", "coordinates": [[)" +
                                 kSquare + "], [" + kSquare +
                                 R"(]]}},
    {"type": "Feature", "geometry": {"type": "GeometryCollection", "geometries": [{"type": "Polygon",
      "coordinates": [[[5, 61, 10], [5.1, 61, 10], [5.1, 61.1, 10], [5, 61, 10]]]}]}}]})";
  const auto polygons = parse_geojson_polygons(collection, kFrame);
  ASSERT_EQ(polygons.size(), 4u);
  ASSERT_EQ(polygons[0].holes.size(), 1u);
  EXPECT_EQ(polygons[0].holes[0].size(), 3u);
  EXPECT_TRUE(polygons[0].contains(kFrame.to_local({61.04, 4.05})));
  EXPECT_FALSE(polygons[0].contains(kFrame.to_local({61.013, 4.035})));  // in the hole
}

TEST(GeoJson, EachRefusalNamesTheFeatureAndRing) {
  const auto in_collection = [](const std::string& geometry) {
    return std::string(R"({"type": "FeatureCollection", "features": [{"type": "Feature", "geometry": )") +
           R"({"type": "Polygon", "coordinates": [)" + kSquare + R"(]}}, {"type": "Feature", "geometry": )" +
           geometry + "}]}";
  };
  const auto expect = [](const std::string& text, const std::string& part) {
    const std::string e = error_of(text);
    EXPECT_NE(e.find(part), std::string::npos) << "'" << e << "' lacks '" << part << "'";
  };
  expect(
      in_collection(R"({"type": "Polygon", "coordinates": [[[4, 61], [4.1, 61], [4.1, 61.1], [4, 61.1]]]})"),
      "feature 1, ring 0: does not close: its last position [4,61.1] differs from its first [4,61]");
  expect(in_collection(R"({"type": "Polygon", "coordinates": [[[4, 61], [4.1, 61], [4, 61]]]})"),
         "feature 1, ring 0: must have at least 4 positions");
  expect(in_collection(R"({"type": "MultiPolygon", "coordinates": [[)" + kSquare +
                       R"(, [[4, 61], [4, 91], [4.1, 61], [4, 61]]]]})"),
         "feature 1, polygon 0, ring 1, position 1: latitude 91 lies beyond ±90°");
  expect(in_collection(R"({"type": "Polygon", "coordinates": [[[4, 61], [190, 61], [4.1, 61.1], [4, 61]]]})"),
         "longitude 190 lies beyond ±180°");
  expect(in_collection(R"({"type": "Polygon", "coordinates": [[[4, 61], ["4", 61], [4.1, 61.1], [4, 61]]]})"),
         "feature 1, ring 0, position 1: must be a position of numbers");
  expect(in_collection(R"({"type": "LineString", "coordinates": [[4, 61], [4.1, 61]]})"),
         "feature 1: a LineString is not an area");
  // A bow tie: its edges cross.
  expect(
      in_collection(
          R"({"type": "Polygon", "coordinates": [[[4, 61], [4.1, 61.1], [4.1, 61], [4, 61.1], [4, 61]]]})"),
      "feature 1: ring 0 (the outer ring): must be a simple polygon");
  expect(R"({"type": "Polygon", "coordinates": [[[4, 61], [4.1, 61]])", "not JSON: syntax error at byte");
  expect(std::string(100, '[') + std::string(100, ']'), "nested deeper than 32 levels");
  expect(R"({"type": "FeatureCollection", "features": []})", "holds no Polygon or MultiPolygon");
  expect(R"({"type": "Feature"})", "a Feature needs a \"geometry\"");
  expect(R"([1, 2])", "a GeoJSON object must be an object with a \"type\"");
}

TEST(GeoJson, AMissingFileOrAFolderCannotBeRead) {
  EXPECT_THROW((void)castaway::geo::read_geojson_file("/nonexistent/land.geojson"), std::invalid_argument);
  EXPECT_THROW((void)castaway::geo::read_geojson_file("/tmp"), std::invalid_argument);
}
