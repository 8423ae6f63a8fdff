#!/usr/bin/python3
"""Reads the map files of a `castaway run` output folder with independent readers and checks them.

  check_geo_outputs.py OUTDIR

- search.geojson: RFC 7946's structure (read as plain JSON), then through GDAL/OGR's GeoJSON driver:
  every geometry valid (GEOS), outer rings counter-clockwise and holes clockwise;
- search.kml: through GDAL/OGR's KML driver (the same features), and its GroundOverlays (read as XML):
  each image exists beside it, four corners on the Earth;
- the probability regions against probability.nc (read with netCDF4): the probability of the cells
  whose centres lie inside each region (shapely) is its stated mass and within 0.5 % of its level.
Exits 1 with a message naming the file and what is wrong.
"""
import json
import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import netCDF4
import numpy as np
import xarray
import shapely.vectorized
import shapely.wkb
from osgeo import ogr

ogr.UseExceptions()
failures = []


def fail(where, what):
    failures.append(f"{where}: {what}")


def signed_area(ring):
    return 0.5 * sum(a[0] * b[1] - b[0] * a[1] for a, b in zip(ring, ring[1:]))


def check_position(where, p):
    if not (isinstance(p, list) and len(p) in (2, 3) and all(isinstance(v, (int, float)) for v in p)):
        fail(where, f"a position must be 2 or 3 numbers, got {p!r}")
        return
    if not (-180 <= p[0] <= 180 and -90 <= p[1] <= 90):
        fail(where, f"[longitude, latitude] out of range: {p!r}")


def check_geojson_structure(path):
    with open(path, encoding="utf-8") as f:
        doc = json.load(f)
    if doc.get("type") != "FeatureCollection":
        fail(path, "the top level must be a FeatureCollection")
    for n, feature in enumerate(doc["features"]):
        where = f"{path}: feature {n} ({feature.get('properties', {}).get('name')})"
        if feature.get("type") != "Feature" or "properties" not in feature:
            fail(where, "not a Feature with properties")
        g = feature["geometry"]
        kind = g["type"]
        if kind == "Point":
            check_position(where, g["coordinates"])
        elif kind == "LineString":
            if len(g["coordinates"]) < 2:
                fail(where, "a LineString needs two positions")
            for p in g["coordinates"]:
                check_position(where, p)
            times = feature["properties"].get("time_s")
            if times is not None and (len(times) != len(g["coordinates"]) or any(b < a for a, b in zip(times, times[1:]))):
                fail(where, "time_s must give one non-decreasing time a position")
            iso = feature["properties"].get("coordTimes")
            if iso is not None and len(iso) != len(g["coordinates"]):
                fail(where, "coordTimes must give one time a position")
        elif kind == "MultiPolygon":
            for polygon in g["coordinates"]:
                for r, ring in enumerate(polygon):
                    if len(ring) < 4 or ring[0] != ring[-1]:
                        fail(where, "a ring must close and hold at least 4 positions (RFC 7946 3.1.6)")
                    for p in ring:
                        check_position(where, p)
                    area = signed_area(ring)
                    if (area > 0) != (r == 0):
                        fail(where, f"ring {r} is {'counter-' if area > 0 else ''}clockwise: RFC 7946 wants outer "
                                    "rings counter-clockwise, holes clockwise")
        else:
            fail(where, f"unexpected geometry {kind}")
    return doc


def read_features(path, driver):
    """(properties, shapely geometry) of every feature of every layer, through OGR."""
    source = ogr.GetDriverByName(driver).Open(path)
    if source is None:
        fail(path, f"OGR's {driver} driver cannot open it")
        return []
    features = []
    for layer in source:
        for feature in layer:
            geometry = feature.GetGeometryRef()
            if geometry is None:
                fail(path, f"feature {feature.GetFID()} of layer {layer.GetName()} has no geometry")
                continue
            if not geometry.IsValid():
                fail(path, f"feature {feature.GetField('name')} is not a valid geometry (GEOS)")
            features.append((feature.items(), shapely.wkb.loads(bytes(geometry.ExportToWkb()))))
    return features


def check_regions(out, doc, features, kml_features):
    path = os.path.join(out, "probability.nc")
    if not os.path.exists(path):
        fail(out, "no probability.nc to check the regions against")
        return 0
    nc = netCDF4.Dataset(path)
    times = nc["time"][:]
    probability = nc["probability"]
    lat, lon = nc["lat"], nc["lon"]
    outside = nc["probability_outside"][:]
    checked = 0
    regions = [f for f in doc["features"] if f["properties"]["kind"] == "probability_region"]
    ogr_regions = [g for p, g in features if p.get("kind") == "probability_region"]
    kml_regions = [g for p, g in kml_features if p.get("kind") == "probability_region"]
    if len(ogr_regions) != len(regions) or len(kml_regions) != len(regions):
        fail(out, f"{len(regions)} regions in the GeoJSON, {len(ogr_regions)} read by OGR, {len(kml_regions)} in the KML")
        return 0
    for region, geometry, kml_geometry in zip(regions, ogr_regions, kml_regions):
        props = region["properties"]
        frame = np.flatnonzero(np.abs(times - props["time_s"]) < 1e-6)
        if frame.size != 1:
            fail(path, f"no frame at {props['time_s']} s for the region {props['name']}")
            continue
        k = int(frame[0])
        p = np.asarray(probability[k, :, :], dtype=float)
        la = np.asarray(lat[k] if lat.ndim == 3 else lat[:], dtype=float)
        lo = np.asarray(lon[k] if lon.ndim == 3 else lon[:], dtype=float)
        total = p.sum() + float(outside[k])
        inside = shapely.vectorized.contains(geometry, lo, la)
        held = p[inside].sum() / total
        where = f"{out}: region {props['name']}"
        if abs(held - props["mass"]) > 1e-6:
            fail(where, f"the cells inside hold {held:.9f}, the file says {props['mass']:.9f}")
        if abs(held - props["level"]) > 0.005 * props["level"]:
            fail(where, f"the cells inside hold {held:.6f}: more than 0.5 % from the level {props['level']}")
        if inside.sum() != props["cells"]:
            fail(where, f"{inside.sum()} cell centres inside, the file says {props['cells']}")
        if abs(kml_geometry.area - geometry.area) > 1e-9 * geometry.area + 1e-12:
            fail(where, f"the KML region's area differs from the GeoJSON's")
        checked += 1
    return checked


def check_kml_overlays(path):
    ns = {"k": "http://www.opengis.net/kml/2.2", "gx": "http://www.google.com/kml/ext/2.2"}
    root = ET.parse(path).getroot()
    overlays = root.findall(".//k:GroundOverlay", ns)
    for o in overlays:
        href = o.find("k:Icon/k:href", ns).text
        if "/" in href or not os.path.isfile(os.path.join(os.path.dirname(path), href)):
            fail(path, f"the overlay image {href} is not a file beside it")
        corners = o.find("gx:LatLonQuad/k:coordinates", ns).text.split()
        if len(corners) != 4:
            fail(path, f"a LatLonQuad needs 4 corners, got {len(corners)}")
        for c in corners:
            lo, la = map(float, c.split(","))
            if not (-180 <= lo <= 180 and -90 <= la <= 90):
                fail(path, f"corner {c} is not on the Earth")
    return len(overlays)


def check_netcdf(out, summary):
    """The map through xarray: CF decoding of the time axis, the coordinates, each frame's total."""
    path = os.path.join(out, "probability.nc")
    ds = xarray.open_dataset(path)
    start = summary["geography"].get("start_time")
    seconds = netCDF4.Dataset(path)["time"][:]
    if start is not None:
        expected = np.datetime64(start.rstrip("Z")) + (np.asarray(seconds) * 1e9).astype("timedelta64[ns]")
        if not np.array_equal(ds["time"].values.astype("datetime64[ns]"), expected.astype("datetime64[ns]")):
            fail(path, f"xarray decodes the times to {ds['time'].values}, expected {expected}")
    for name in ("lat", "lon"):
        if name not in ds["probability"].coords:
            fail(path, f"xarray does not see {name} as a coordinate of probability")
    totals = ds["probability"].sum(dim=("y", "x")).values + ds["probability_outside"].values
    if not (np.all(totals > 0) and np.all(totals <= 1 + 1e-9)):
        fail(path, f"frame totals {totals} are not probabilities")
    return ds.sizes["time"]


def check_routes(out, summary):
    """Each aircraft's .plan and .waypoints through the strict reader, against the planned track."""
    geo = summary.get("geographic_outputs", {})
    origin = summary["geography"]["origin"]
    checked = 0
    for route in geo.get("routes", []):
        where = f"{out}: route of {route['vehicle']}"
        if route["timed_deviation_m"] > route["tolerance_m"] + 1e-9:
            fail(where, f"strays {route['timed_deviation_m']} m from the plan, beyond its {route['tolerance_m']} m")
        if route.get("crosses_no_fly_zone") is not None:
            fail(where, f"a leg crosses the no-fly zone {route['crosses_no_fly_zone']}")
        if "files" not in route:
            continue
        plan, waypoints = (os.path.join(out, f) for f in route["files"])
        result = subprocess.run(
            [sys.executable, os.path.join(os.path.dirname(os.path.abspath(__file__)), "check_routes.py"),
             "--plan", plan, "--waypoints", waypoints, "--trajectory", os.path.join(out, "trajectory.csv"),
             "--vehicle", route["vehicle"], "--origin", f"{origin['latitude']},{origin['longitude']}",
             "--tolerance", str(route["tolerance_m"] + 1e-6)], capture_output=True, text=True)
        if result.returncode != 0:
            fail(where, "check_routes.py: " + result.stderr.strip())
        checked += 1
    check = geo.get("route_check")
    if check is not None and check["loss"] > 0.005:
        fail(out, f"flying the routes loses {check['loss']:.5f} of P at the end, more than 0.005")
    return checked, check


def main():
    out = sys.argv[1]
    geojson = os.path.join(out, "search.geojson")
    kml = os.path.join(out, "search.kml")
    doc = check_geojson_structure(geojson)
    features = read_features(geojson, "GeoJSON")
    # LIBKML reads the GroundOverlays as polygons without a kind: they are checked as XML below.
    kml_all = read_features(kml, "LIBKML")
    kml_features = [(p, g) for p, g in kml_all if p.get("kind")]
    kinds = {}
    for p, _ in features:
        kinds[p["kind"]] = kinds.get(p["kind"], 0) + 1
    for kind in ("datum", "flown_path", "probability_region"):
        if kind not in kinds:
            fail(geojson, f"no {kind} feature")
    if len(kml_features) != len(features):
        fail(kml, f"{len(kml_features)} features read by OGR, the GeoJSON has {len(features)}")
    with open(os.path.join(out, "summary.json"), encoding="utf-8") as f:
        summary = json.load(f)
    frames = check_netcdf(out, summary)
    routes, route_check = check_routes(out, summary)
    regions = check_regions(out, doc, features, kml_features)
    overlays = check_kml_overlays(kml)
    if overlays != len(kml_all) - len(kml_features):
        fail(kml, f"{overlays} GroundOverlays, but OGR read {len(kml_all) - len(kml_features)} features without a kind")
    if failures:
        print("\n".join(failures), file=sys.stderr)
        sys.exit(1)
    print(f"{out}: {len(features)} features ({', '.join(f'{k} {v}' for k, v in sorted(kinds.items()))}), "
          f"{regions} regions within 0.5 % of their level, {overlays} ground overlays, {frames} NetCDF frames, "
          f"{routes} routes" + (f" (P {route_check['route_pod']:.5f} on the routes, {route_check['planned_pod']:.5f} "
                                f"planned)" if route_check else "") + ": OK")


main()
