#pragma once
// Internal to castaway::scenario, without YAML: what the composition of a scenario (scenario.cpp)
// shares with its parsers: the number format of messages, the mapping of the library's errors to
// keys, and the domain values a scenario derives from its sections.

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "castaway/core/predict.hpp"
#include "castaway/scenario/scenario.hpp"

namespace castaway::detail {

[[nodiscard]] double degrees_to_radians(double degrees);
//! Shortest text that reads back as the same double; whole numbers without an exponent.
[[nodiscard]] std::string format_number(double value);
//! The validate() methods of the option structs write "section.key: constraint": that split into
//! key and constraint when the key lies within `section` (or names any key, with `any_section`),
//! else the message whole under `section`.
[[nodiscard]] std::pair<std::string, std::string> split_message(const std::string& message,
                                                                const std::string& section,
                                                                bool any_section = false);
//! The key and constraint of an error thrown while building `section`'s values: a ParameterError's
//! field mapped to its key (key_of_field, preferring a key `written` says the file has; the section
//! itself when the key lies outside it, unless `any_section`), else split_message().
[[nodiscard]] std::pair<std::string, std::string> split_error(
    const std::logic_error& error, const std::string& section, bool any_section,
    const std::function<bool(std::string_view)>& written = {});
//! Which of a pattern's placement keys were written: those not written are resolved from the
//! prior and the target once all sections are read (resolve_pattern_defaults).
struct PatternKeys {
  bool datum = false;
  bool orientation = false;
  bool half_extent = false;
};

//! The kernel model of a drifting target; nullptr for a stationary one. Throws
//! std::invalid_argument for invalid parameters.
[[nodiscard]] std::unique_ptr<KernelMotion> make_kernel_motion(const MotionSpec& motion);
//! convolution: separable needs a kernel that factors into an x and a y part at the scenario's
//! step and cell size; otherwise the first prediction would fail mid-mission.
void check_convolution(const Scenario& s);
//! The placement keys a pattern planner was not given, from the prior and the target's drift.
void resolve_pattern_defaults(Scenario& s, const PatternKeys& keys);

}  // namespace castaway::detail
