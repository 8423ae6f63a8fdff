#!/usr/bin/python3
"""A strict, independent reader of the route files castaway writes for an autopilot.

  check_routes.py --plan ROUTE.plan --waypoints ROUTE.waypoints
                  [--trajectory trajectory.csv --vehicle NAME --origin LAT,LON
                   [--max-distance M] [--tolerance M]]

Fails (exit status 1, one line per problem on stderr) on:
- a QGroundControl plan file missing a field QGroundControl's loader requires (PlanMasterController,
  MissionController::_loadJsonMissionFileV2, MissionItem/SimpleMissionItem::load,
  GeoFenceController, QGCFencePolygon, QGCMapPolygon, RallyPointController), or with one of the
  wrong JSON type or out of range;
- a waypoint list that is not "QGC WPL 110" followed by lines of 12 TAB-separated numeric fields,
  numbered from 0, with the home position first (current 1) and the waypoints after it (current 0);
- the two files disagreeing on the waypoints;
- with the trajectory: a waypoint farther than --max-distance from every planned pose of the vehicle,
  or (with --tolerance) a planned pose of its flight farther than the tolerance from the route.

Python's standard library only. The geodesy is Vincenty's (WGS84, to a fraction of a millimetre),
giving the same azimuthal equidistant frame as castaway's LocalFrame.
"""

import argparse
import csv
import json
import math
import sys

problems = []


def problem(text):
    problems.append(text)


def is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def is_integer(value):
    return is_number(value) and float(value) == int(value)


def require(obj, key, kind, where, required=True, null_ok=False):
    """The value of obj[key] if it is of `kind` ("number", "integer", "bool", "string", "array",
    "object"); None (and a problem when required) otherwise."""
    if not isinstance(obj, dict):
        problem(f"{where}: not an object")
        return None
    if key not in obj:
        if required:
            problem(f"{where}: required key '{key}' missing")
        return None
    value = obj[key]
    if value is None and null_ok:
        return None
    checks = {
        "number": is_number,
        "integer": is_integer,
        "bool": lambda v: isinstance(v, bool),
        "string": lambda v: isinstance(v, str),
        "array": lambda v: isinstance(v, list),
        "object": lambda v: isinstance(v, dict),
    }
    if not checks[kind](value):
        problem(f"{where}: '{key}' must be {'null or ' if null_ok else ''}a JSON {kind}, got {json.dumps(value)}")
        return None
    return value


def check_latlon(lat, lon, where):
    ok = is_number(lat) and is_number(lon) and -90.0 <= lat <= 90.0 and -180.0 <= lon <= 180.0
    if not ok:
        problem(f"{where}: latitude/longitude {lat!r}, {lon!r} out of range")
    return ok


def check_plan(path):
    """The waypoints [(lat, lon, alt)] of a plan file."""
    try:
        with open(path, encoding="utf-8") as f:
            plan = json.load(f)
    except (OSError, ValueError) as e:
        problem(f"{path}: not readable JSON: {e}")
        return []
    if not isinstance(plan, dict):
        problem(f"{path}: the top level is not an object")
        return []
    if require(plan, "fileType", "string", path) not in (None, "Plan"):
        problem(f"{path}: fileType must be 'Plan'")
    if require(plan, "version", "integer", path) not in (None, 1):
        problem(f"{path}: version must be 1")
    if require(plan, "groundStation", "string", path) not in (None, "QGroundControl"):
        problem(f"{path}: groundStation must be 'QGroundControl'")
    mission = require(plan, "mission", "object", path)
    fence = require(plan, "geoFence", "object", path)
    rally = require(plan, "rallyPoints", "object", path)
    waypoints = []
    if mission is not None:
        where = f"{path}: mission"
        if require(mission, "version", "integer", where) not in (None, 2):
            problem(f"{where}: version must be 2")
        firmware = require(mission, "firmwareType", "integer", where)
        if firmware is not None and not 0 <= firmware <= 20:
            problem(f"{where}: firmwareType {firmware} is no MAV_AUTOPILOT")
        vehicle = require(mission, "vehicleType", "integer", where, required=False)
        if vehicle is not None and not 0 <= vehicle <= 50:
            problem(f"{where}: vehicleType {vehicle} is no MAV_TYPE")
        for key in ("cruiseSpeed", "hoverSpeed"):
            speed = require(mission, key, "number", where, required=False)
            if speed is not None and not speed > 0:
                problem(f"{where}: {key} must be positive")
        mode = require(mission, "globalPlanAltitudeMode", "integer", where, required=False)
        if mode is not None and not 0 <= mode <= 5:
            problem(f"{where}: globalPlanAltitudeMode {mode} out of range")
        home = require(mission, "plannedHomePosition", "array", where)
        if home is not None:
            if len(home) != 3 or not all(is_number(v) for v in home):
                problem(f"{where}: plannedHomePosition must be 3 numbers [lat, lon, alt]")
            else:
                check_latlon(home[0], home[1], f"{where}: plannedHomePosition")
        items = require(mission, "items", "array", where)
        jump_ids = set()
        for i, item in enumerate(items or []):
            w = f"{where}: item {i}"
            if not isinstance(item, dict):
                problem(f"{w}: not an object")
                continue
            kind = require(item, "type", "string", w)
            if kind != "SimpleItem":
                problem(f"{w}: type must be 'SimpleItem' (got {kind!r})")
                continue
            frame = require(item, "frame", "integer", w)
            command = require(item, "command", "integer", w)
            require(item, "autoContinue", "bool", w)
            jump = require(item, "doJumpId", "integer", w, required=False)
            if jump is not None:
                if jump in jump_ids:
                    problem(f"{w}: doJumpId {jump} repeated")
                jump_ids.add(jump)
            params = require(item, "params", "array", w)
            if params is None:
                continue
            if len(params) != 7:
                problem(f"{w}: params must hold 7 values (got {len(params)})")
                continue
            for k, p in enumerate(params):
                if not (p is None or is_number(p)):
                    problem(f"{w}: param {k + 1} must be a number or null (got {json.dumps(p)})")
            altitude_keys = ("AltitudeMode", "Altitude", "AMSLAltAboveTerrain")
            if any(k in item for k in altitude_keys):
                require(item, "AltitudeMode", "integer", w)
                altitude = require(item, "Altitude", "number", w, null_ok=True)
                require(item, "AMSLAltAboveTerrain", "number", w, null_ok=True)
                if altitude is not None and is_number(params[6]) and altitude != params[6]:
                    problem(f"{w}: Altitude {altitude} differs from param 7 {params[6]}")
            if command == 16:
                if frame not in (0, 3, 10):
                    problem(f"{w}: a waypoint's frame must be global (0, 3 or 10), got {frame}")
                if not (is_number(params[1]) and params[1] >= 0):
                    problem(f"{w}: the acceptance radius (param 2) must be a number >= 0")
                if check_latlon(params[4], params[5], w) and is_number(params[6]):
                    waypoints.append((params[4], params[5], params[6]))
                else:
                    problem(f"{w}: a waypoint needs a numeric altitude")
    if fence is not None:
        where = f"{path}: geoFence"
        if require(fence, "version", "integer", where) not in (None, 2):
            problem(f"{where}: version must be 2")
        require(fence, "circles", "array", where)
        for i, polygon in enumerate(require(fence, "polygons", "array", where) or []):
            w = f"{where}: polygon {i}"
            if require(polygon, "version", "integer", w) not in (None, 1, 2):
                problem(f"{w}: version must be 1 (or 2)")
            require(polygon, "inclusion", "bool", w)
            vertices = require(polygon, "polygon", "array", w)
            if vertices is None:
                continue
            if len(vertices) < 3:
                problem(f"{w}: fewer than 3 vertices")
            for k, v in enumerate(vertices):
                if not (isinstance(v, list) and len(v) == 2):
                    problem(f"{w}: vertex {k} must be [lat, lon]")
                else:
                    check_latlon(v[0], v[1], f"{w}: vertex {k}")
    if rally is not None:
        where = f"{path}: rallyPoints"
        if require(rally, "version", "integer", where) not in (None, 2):
            problem(f"{where}: version must be 2")
        for i, point in enumerate(require(rally, "points", "array", where) or []):
            if not (isinstance(point, list) and len(point) == 3 and all(is_number(v) for v in point)):
                problem(f"{where}: point {i} must be [lat, lon, alt]")
    if mission is not None and not waypoints:
        problem(f"{path}: no waypoint")
    return waypoints


def check_waypoint_list(path):
    """The waypoints [(lat, lon, alt)] of a QGC WPL 110 file, home left out."""
    try:
        with open(path, encoding="ascii", newline="") as f:
            lines = f.read().split("\n")
    except (OSError, ValueError) as e:
        problem(f"{path}: not readable ASCII text: {e}")
        return []
    if lines and lines[-1] == "":
        lines.pop()
    if not lines or lines[0].rstrip("\r") != "QGC WPL 110":
        problem(f"{path}: the first line must be 'QGC WPL 110'")
        return []
    waypoints = []
    if len(lines) < 3:
        problem(f"{path}: needs the home line and at least one waypoint")
    for n, line in enumerate(lines[1:]):
        w = f"{path}: line {n + 2}"
        fields = line.rstrip("\r").split("\t")
        if len(fields) != 12:
            problem(f"{w}: {len(fields)} TAB-separated fields, not 12")
            continue
        try:
            values = [float(v) for v in fields]
        except ValueError:
            problem(f"{w}: a field is not a number: {fields}")
            continue
        if not all(math.isfinite(v) for v in values):
            problem(f"{w}: a field is not finite")
            continue
        for k in (0, 1, 2, 3, 11):
            if values[k] != int(values[k]) or not fields[k].lstrip("-").isdigit():
                problem(f"{w}: field {k + 1} must be an integer (got {fields[k]})")
        index, current, frame, command, autocontinue = (int(values[k]) for k in (0, 1, 2, 3, 11))
        if index != n:
            problem(f"{w}: INDEX {index}, expected {n}")
        if current != (1 if n == 0 else 0):
            problem(f"{w}: CURRENT WP must be {1 if n == 0 else 0} (the home position first)")
        if autocontinue not in (0, 1):
            problem(f"{w}: AUTOCONTINUE must be 0 or 1")
        if n == 0 and frame != 0:
            problem(f"{w}: the home position's frame must be 0 (global, absolute)")
        if command == 16 and frame not in (0, 3, 10):
            problem(f"{w}: a waypoint's frame must be global (0, 3 or 10), got {frame}")
        if command != 16:
            problem(f"{w}: COMMAND {command}, expected 16 (MAV_CMD_NAV_WAYPOINT)")
        lat, lon, alt = values[8], values[9], values[10]
        decimals = [len(fields[k].split(".")[1]) if "." in fields[k] else 0 for k in (8, 9)]
        if min(decimals) < 8:
            problem(f"{w}: latitude and longitude need 8 decimals or more (millimetres)")
        if check_latlon(lat, lon, w) and n > 0:
            waypoints.append((lat, lon, alt))
    return waypoints


# WGS84
A = 6378137.0
F = 1.0 / 298.257223563
B = A * (1.0 - F)


def vincenty_inverse(lat1, lon1, lat2, lon2):
    """Geodesic distance [m] and azimuth at the first point [rad, clockwise from north]."""
    if lat1 == lat2 and lon1 == lon2:
        return 0.0, 0.0
    L = math.radians(lon2 - lon1)
    U1 = math.atan((1.0 - F) * math.tan(math.radians(lat1)))
    U2 = math.atan((1.0 - F) * math.tan(math.radians(lat2)))
    sinU1, cosU1, sinU2, cosU2 = math.sin(U1), math.cos(U1), math.sin(U2), math.cos(U2)
    lam = L
    for _ in range(200):
        sinLam, cosLam = math.sin(lam), math.cos(lam)
        sinSigma = math.hypot(cosU2 * sinLam, cosU1 * sinU2 - sinU1 * cosU2 * cosLam)
        if sinSigma == 0.0:
            return 0.0, 0.0
        cosSigma = sinU1 * sinU2 + cosU1 * cosU2 * cosLam
        sigma = math.atan2(sinSigma, cosSigma)
        sinAlpha = cosU1 * cosU2 * sinLam / sinSigma
        cos2Alpha = 1.0 - sinAlpha * sinAlpha
        cos2SigmaM = cosSigma - 2.0 * sinU1 * sinU2 / cos2Alpha if cos2Alpha != 0.0 else 0.0
        C = F / 16.0 * cos2Alpha * (4.0 + F * (4.0 - 3.0 * cos2Alpha))
        previous = lam
        lam = L + (1.0 - C) * F * sinAlpha * (
            sigma + C * sinSigma * (cos2SigmaM + C * cosSigma * (-1.0 + 2.0 * cos2SigmaM * cos2SigmaM)))
        if abs(lam - previous) < 1e-13:
            break
    u2 = cos2Alpha * (A * A - B * B) / (B * B)
    AA = 1.0 + u2 / 16384.0 * (4096.0 + u2 * (-768.0 + u2 * (320.0 - 175.0 * u2)))
    BB = u2 / 1024.0 * (256.0 + u2 * (-128.0 + u2 * (74.0 - 47.0 * u2)))
    deltaSigma = BB * sinSigma * (cos2SigmaM + BB / 4.0 * (
        cosSigma * (-1.0 + 2.0 * cos2SigmaM * cos2SigmaM)
        - BB / 6.0 * cos2SigmaM * (-3.0 + 4.0 * sinSigma * sinSigma) * (-3.0 + 4.0 * cos2SigmaM * cos2SigmaM)))
    s = B * AA * (sigma - deltaSigma)
    azimuth = math.atan2(cosU2 * math.sin(lam), cosU1 * sinU2 - sinU1 * cosU2 * math.cos(lam))
    return s, azimuth


def to_local(origin, lat, lon):
    """The azimuthal equidistant frame of castaway's LocalFrame: x east, y north [m]."""
    s, azimuth = vincenty_inverse(origin[0], origin[1], lat, lon)
    return s * math.sin(azimuth), s * math.cos(azimuth)


def segment_distance(p, a, b):
    dx, dy = b[0] - a[0], b[1] - a[1]
    length2 = dx * dx + dy * dy
    u = 0.0 if length2 == 0.0 else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length2))
    return math.hypot(p[0] - a[0] - u * dx, p[1] - a[1] - u * dy)


def check_against_trajectory(waypoints, path, vehicle, origin, max_distance, tolerance):
    poses, flying = [], []
    try:
        with open(path, encoding="utf-8", newline="") as f:
            rows = [row for row in csv.DictReader(f) if row["vehicle"] == vehicle]
    except (OSError, KeyError, ValueError) as e:
        problem(f"{path}: not a castaway trajectory: {e}")
        return
    if not rows:
        problem(f"{path}: no pose of vehicle {vehicle!r}")
        return
    rows.sort(key=lambda row: int(row["step"]))
    for k, row in enumerate(rows):
        poses.append((float(row["x_m"]), float(row["y_m"])))
        if k > 0 and row["scanned"] == "1":
            if not flying or flying[-1] != k - 1:
                flying.append(k - 1)  # the pose at launch
            flying.append(k)
    route = [to_local(origin, lat, lon) for lat, lon, _ in waypoints]
    for i, w in enumerate(route):
        nearest = min(math.hypot(w[0] - p[0], w[1] - p[1]) for p in poses)
        if nearest > max_distance:
            problem(f"waypoint {i + 1} lies {nearest:.3f} m from the planned track (most {max_distance} m)")
    if tolerance is not None and len(route) >= 2:
        worst = 0.0
        for k in set(flying):
            d = min(segment_distance(poses[k], route[j], route[j + 1]) for j in range(len(route) - 1))
            worst = max(worst, d)
        if worst > tolerance:
            problem(f"a planned pose lies {worst:.3f} m from the route (tolerance {tolerance} m)")
        print(f"largest distance of a planned pose from the route: {worst:.3f} m")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--plan", required=True)
    parser.add_argument("--waypoints", required=True)
    parser.add_argument("--trajectory")
    parser.add_argument("--vehicle")
    parser.add_argument("--origin", help="LAT,LON of the local frame [deg]")
    parser.add_argument("--max-distance", type=float, default=0.01, help="[m] (default 0.01)")
    parser.add_argument("--tolerance", type=float, help="[m]")
    args = parser.parse_args()
    from_plan = check_plan(args.plan)
    from_list = check_waypoint_list(args.waypoints)
    if len(from_plan) != len(from_list):
        problem(f"{len(from_plan)} waypoints in the plan, {len(from_list)} in the waypoint list")
    else:
        for i, (a, b) in enumerate(zip(from_plan, from_list)):
            if abs(a[0] - b[0]) > 1e-8 or abs(a[1] - b[1]) > 1e-8 or abs(a[2] - b[2]) > 1e-3:
                problem(f"waypoint {i + 1}: the plan has {a}, the waypoint list {b}")
    if args.trajectory:
        if not args.vehicle or not args.origin:
            parser.error("--trajectory needs --vehicle and --origin")
        origin = tuple(float(v) for v in args.origin.split(","))
        check_against_trajectory(from_plan, args.trajectory, args.vehicle, origin, args.max_distance,
                                 args.tolerance)
    for p in problems[:20]:
        print(f"check_routes: {p}", file=sys.stderr)
    if len(problems) > 20:
        print(f"check_routes: ... and {len(problems) - 20} more problems", file=sys.stderr)
    if problems:
        return 1
    print(f"check_routes: {args.plan} and {args.waypoints} are valid ({len(from_plan)} waypoints)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
