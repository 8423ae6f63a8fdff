#!/usr/bin/python3
"""Reads a probability map NetCDF file written by castaway (probability_map_netcdf) with netCDF4,
xarray, GDAL's osr (its crs_wkt) and ncdump, and checks it against what the C++ side computed.

Usage: check_netcdf_map.py MAP.nc EXPECTED.json

EXPECTED.json: {"moving": bool, "nx": int, "ny": int, "cell_size": m, "origin": [lat, lon],
"start_time": "ISO 8601" or null, "scenario": name, "frames": [{"time": s, "step": k,
"time_iso": "ISO 8601" or null, "x_min": m, "y_min": m, "total": Σ mass, "outside": m,
"cells": [{"i", "j", "mass", "x", "y", "lat", "lon"}]}]}.
Exit status 0 when every check passes; 1 with the failed checks listed otherwise.
"""

import json
import struct
import subprocess
import sys

try:
    import netCDF4
    import numpy as np
    import xarray
    from osgeo import gdal, osr
except ImportError as error:  # the Debian packages python3-netcdf4 python3-xarray python3-gdal
    print(f"check_netcdf_map.py: {error} (apt-get install python3-netcdf4 python3-xarray python3-gdal)")
    sys.exit(1)

failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
    return condition


def main(path, expected_path):
    with open(expected_path) as f:
        expected = json.load(f)
    nt, ny, nx = len(expected["frames"]), expected["ny"], expected["nx"]
    moving = expected["moving"]

    # ---- the file ends where its HDF5 superblock says (the library's 64 KiB blocks are cut back)
    with open(path, "rb") as f:
        image = f.read()
    check(image[:8] == b"\x89HDF\r\n\x1a\n", "HDF5 signature")
    end_at = {0: 40, 1: 44, 2: 28, 3: 28}.get(image[8])
    if check(end_at is not None, f"HDF5 superblock version {image[8]}"):
        end = struct.unpack_from("<Q", image, end_at)[0]
        check(end == len(image), f"file of {len(image)} bytes, HDF5 end of file at {end}")

    # ---- netCDF4: attributes, shapes, compression, values
    ds = netCDF4.Dataset(path)
    check(ds.data_model == "NETCDF4", f"data model {ds.data_model}")
    check(ds.Conventions == "CF-1.8", "Conventions")
    for name in ("title", "institution", "source", "history", "references", "scenario"):
        check(name in ds.ncattrs(), f"global attribute {name}")
        check(name == "scenario" or ds.getncattr(name) != "", f"global attribute {name} is not empty")
    check(ds.institution.startswith("castaway "), "institution names castaway and its version")
    check("Bourgault" in ds.references, "references the paper")
    check(ds.scenario == expected["scenario"], f"scenario attribute {ds.scenario!r}")
    check(ds.grid_follows_drift == ("true" if moving else "false"), "grid_follows_drift")
    check(dict((k, len(v)) for k, v in ds.dimensions.items()) == {"time": nt, "y": ny, "x": nx},
          f"dimensions {ds.dimensions}")

    crs = ds["crs"]
    check(crs.grid_mapping_name == "azimuthal_equidistant", "grid_mapping_name")
    check(crs.latitude_of_projection_origin == expected["origin"][0], "latitude_of_projection_origin")
    check(crs.longitude_of_projection_origin == expected["origin"][1], "longitude_of_projection_origin")
    check(crs.false_easting == 0 and crs.false_northing == 0, "false easting/northing")
    check(crs.semi_major_axis == 6378137.0 and crs.inverse_flattening == 298.257223563, "WGS84")

    p = ds["probability"]
    check(p.dimensions == ("time", "y", "x") and p.dtype == np.float64, f"probability {p.dimensions} {p.dtype}")
    check(p.units == "1" and p.grid_mapping == "crs", "probability units, grid_mapping")
    check(p.long_name == "probability that the target is in the cell, given no detection so far", "long_name")
    for name in p.coordinates.split():
        check(name in ds.variables, f"coordinates names {name}, which exists")
    filters = p.filters()
    check(filters["zlib"] and filters["shuffle"], f"probability compressed: {filters}")
    check(p.chunking() == [1, ny, nx], f"chunked per frame: {p.chunking()}")

    x, y = (ds["x_projection"], ds["y_projection"]) if moving else (ds["x"], ds["y"])
    check(x.units == "m" and y.units == "m", "x, y units")
    check(x.standard_name == "projection_x_coordinate" and y.standard_name == "projection_y_coordinate",
          "x/y standard names")
    lat, lon = ds["lat"], ds["lon"]
    check(lat.standard_name == "latitude" and lon.standard_name == "longitude", "lat/lon standard names")
    check(lat.units == "degrees_north" and lon.units == "degrees_east", "lat/lon units")
    geo_dims = ("time", "y", "x") if moving else ("y", "x")
    check(lat.dimensions == geo_dims and lon.dimensions == geo_dims, f"lat/lon dims {lat.dimensions}")
    if moving:
        check(p.coordinates.split() == ["lat", "lon", "x_projection", "y_projection"], "moving coordinates")
        check("x" not in ds.variables and "y" not in ds.variables, "no fixed x(x), y(y) on a moving grid")
        check(x.dimensions == ("time", "x") and y.dimensions == ("time", "y"), "x/y_projection dims")
    else:
        check(p.coordinates == "lat lon", "fixed coordinates")
        check(x.dimensions == ("x",) and y.dimensions == ("y",), "x(x), y(y)")
        check(x.axis == "X" and y.axis == "Y", "x, y axes")

    t = ds["time"]
    check(t.axis == "T", "time axis T")
    if expected["start_time"] is None:
        check(t.units == "s" and "start of the mission" in t.long_name, f"time without a date: {t.units}")
    else:
        check(t.units == "seconds since " + expected["start_time"] and t.calendar == "standard",
              f"time units {t.units}")
        dates = netCDF4.num2date(t[:], t.units, t.calendar, only_use_cftime_datetimes=False)
        for k, frame in enumerate(expected["frames"]):
            want = np.datetime64(frame["time_iso"].rstrip("Z"), "us")
            check(np.datetime64(dates[k].isoformat(), "us") == want, f"num2date frame {k}: {dates[k]}")

    probability = p[:]
    outside = ds["probability_outside"][:]
    step = ds["step"][:]
    for k, frame in enumerate(expected["frames"]):
        check(t[k] == frame["time"] and step[k] == frame["step"], f"frame {k} time/step")
        check(outside[k] == frame["outside"], f"frame {k} outside mass")
        total = probability[k].sum() + outside[k]
        check(abs(total - frame["total"]) < 1e-12, f"frame {k}: Σ probability + outside = {total}, "
              f"belief total {frame['total']}")
        check(np.all(probability[k] >= 0.0), f"frame {k} non-negative")
        for c in frame["cells"]:
            i, j = c["i"], c["j"]
            check(probability[k, j, i] == c["mass"], f"frame {k} cell ({i}, {j}) mass")
            if moving:
                cx, cy = x[k, i], y[k, j]
                clat, clon = lat[k, j, i], lon[k, j, i]
            else:
                cx, cy = x[i], y[j]
                clat, clon = lat[j, i], lon[j, i]
            check(abs(cx - c["x"]) < 1e-9 and abs(cy - c["y"]) < 1e-9, f"frame {k} cell ({i}, {j}) x, y")
            check(abs(clat - c["lat"]) < 1e-12 and abs(clon - c["lon"]) < 1e-12,
                  f"frame {k} cell ({i}, {j}) lat/lon {clat}, {clon} against {c['lat']}, {c['lon']}")

    # ---- crs_wkt through GDAL/PROJ: the same map as LocalFrame's GeographicLib one, to a millimetre
    srs = osr.SpatialReference()
    check(srs.ImportFromWkt(crs.crs_wkt) == 0, "crs_wkt parses")
    wgs84 = osr.SpatialReference()
    wgs84.ImportFromEPSG(4326)
    wgs84.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
    srs.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
    to_geographic = osr.CoordinateTransformation(srs, wgs84)
    for frame in expected["frames"]:
        for c in frame["cells"]:
            plon, plat, _ = to_geographic.TransformPoint(c["x"], c["y"])
            metres = np.hypot((plat - c["lat"]) * 111e3, (plon - c["lon"]) * 111e3 * np.cos(np.radians(plat)))
            check(metres < 1e-3, f"PROJ puts cell ({c['i']}, {c['j']}) {metres} m from GeographicLib")
    ds.close()

    # ---- GDAL's netCDF driver: the fixed grid's geotransform in the frame, each frame a band (GDAL
    # turns the south-up rows north-up); a moving grid has none, and lat/lon as geolocation arrays
    raster = gdal.Open(f'NETCDF:"{path}":probability')
    if check(raster is not None, "GDAL opens the probability"):
        check(raster.RasterXSize == nx and raster.RasterYSize == ny and raster.RasterCount == nt,
              f"GDAL size {raster.RasterXSize} x {raster.RasterYSize} x {raster.RasterCount}")
        transform = raster.GetGeoTransform()
        if moving:
            check(transform == (0.0, 1.0, 0.0, 0.0, 0.0, 1.0), f"GDAL: no geotransform {transform}")
            check(raster.GetMetadata("GEOLOCATION").get("X_DATASET", "").endswith(":lon"), "GDAL geolocation")
        else:
            f0 = expected["frames"][0]
            cell = expected["cell_size"]
            want = (f0["x_min"], cell, 0.0, f0["y_min"] + ny * cell, 0.0, -cell)
            check(np.allclose(transform, want, rtol=0, atol=1e-6), f"GDAL geotransform {transform} != {want}")
        for k in range(nt):
            band = raster.GetRasterBand(k + 1).ReadAsArray()
            check(np.array_equal(np.flipud(band), probability[k]), f"GDAL band {k + 1} is frame {k} north up")
    raster = None

    # ---- xarray: decodes the time axis, sees lat/lon as coordinates
    xds = xarray.open_dataset(path)
    check(xds["probability"].dims == ("time", "y", "x"), f"xarray dims {xds['probability'].dims}")
    check("lat" in xds.coords and "lon" in xds.coords, f"xarray coordinates {list(xds.coords)}")
    if expected["start_time"] is not None:
        check(np.issubdtype(xds["time"].dtype, np.datetime64), f"xarray time dtype {xds['time'].dtype}")
        want = np.array([np.datetime64(f["time_iso"].rstrip("Z"), "ns") for f in expected["frames"]])
        check(np.array_equal(xds["time"].values, want), f"xarray times {xds['time'].values} against {want}")
    sums = xds["probability"].sum(dim=("y", "x")).values + xds["probability_outside"].values
    check(np.allclose(sums, [f["total"] for f in expected["frames"]], rtol=0, atol=1e-12), "xarray sums")
    xds.close()

    # ---- ncdump -h
    dump = subprocess.run(["ncdump", "-h", path], capture_output=True, text=True)
    check(dump.returncode == 0, f"ncdump -h exit {dump.returncode}: {dump.stderr}")
    check("double probability(time, y, x)" in dump.stdout, "ncdump shows probability(time, y, x)")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__)
        sys.exit(2)
    main(sys.argv[1], sys.argv[2])
    for failure in failures:
        print("FAILED:", failure)
    if not failures:
        print("check_netcdf_map.py: all checks passed")
    sys.exit(1 if failures else 0)
