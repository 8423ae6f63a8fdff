#pragma once
//! Wind and surface current read from NetCDF files following the CF conventions.

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include "castaway/core/field.hpp"
#include "castaway/geo/local_frame.hpp"
#include "castaway/geo/utc_time.hpp"

namespace castaway::geo {

//! Which vector a file is searched for, by the CF standard names of its components:
//! wind: eastward_wind/northward_wind, or x_wind/y_wind (along the projected grid's axes);
//! current: [surface_]eastward/northward_sea_water_velocity, or x_/y_sea_water_velocity.
enum class FieldQuantity { wind, current };

//! A file that cannot be used: missing, not NetCDF, without the variables, with units, a grid or a
//! time axis it does not support. The message names the file and, where there is one, the variable.
class FieldFileError : public std::runtime_error {
 public:
  FieldFileError(std::string path, std::string variable, const std::string& problem);
  [[nodiscard]] const std::string& path() const { return path_; }
  //! The variable at fault; empty for the file as a whole.
  [[nodiscard]] const std::string& variable() const { return variable_; }

 private:
  std::string path_;
  std::string variable_;
};

struct NetcdfFieldOptions {
  //! Where the file has no data (outside its grid or time axis, missing values).
  FieldFallback fallback;
  void validate() const { fallback.validate(); }
};

//! The field of `quantity` in the CF NetCDF file at `path`, in `frame`'s axes on the mission clock
//! whose zero is `clock_zero`. Grids: regular latitude/longitude (1-D coordinate variables), or
//! projected (projection_x/y_coordinate in m or km) with a grid_mapping lambert_conformal_conic or
//! transverse_mercator; other dimensions of the components must have length 1; a `time` axis
//! (seconds|minutes|hours|days since a date-time, standard calendar), or none (constant in time).
//! Values: scale_factor/add_offset applied; _FillValue/missing_value (or NaN) are no data; units
//! must be m/s. Interpolation bilinear in the source grid's coordinates and linear in time; grid-
//! relative components are rotated to east/north by the projection's meridian convergence, then to
//! the frame's axes. Where a frame point lies in the source grid (and the rotation there) is
//! interpolated bilinearly between frame points 250 m apart, worked out once per 4 km tile as points
//! reach it: within 1.2 mm of the exact projections, at a tenth of their cost per call (a Monte Carlo
//! object asks at every step). The whole of both components is read into memory. Throws
//! FieldFileError.
[[nodiscard]] std::unique_ptr<VectorField> read_netcdf_field(const std::filesystem::path& path,
                                                             FieldQuantity quantity, const LocalFrame& frame,
                                                             UtcTime clock_zero,
                                                             const NetcdfFieldOptions& options = {});

//! The reference instant of CF time units "<unit> since <date-time>" and the unit's length [s]:
//! the date may have one-digit months and days, a space or 'T' before the time, the zone given as
//! "+hh:mm", "Z", "UTC" or left out (UTC). Throws std::invalid_argument.
struct CfTimeUnits {
  double unit_seconds = 1.0;  //!< [s]
  UtcTime reference;
};
[[nodiscard]] CfTimeUnits parse_cf_time_units(std::string_view units);

//! True when `units` spells metres per second (m/s, m s-1, m s**-1, m.s-1, meter second-1, ...).
[[nodiscard]] bool is_metres_per_second(std::string_view units);

}  // namespace castaway::geo
