#pragma once
//! A parameter outside what a model or an algorithm accepts, as data: which field and the
//! constraint it breaks. Fields are named as the library's types name them
//! ("RadarParameters.p_std", "MissionOptions.duration"; a type alone, "RadarParameters", for a
//! constraint across its fields); a file format maps them to its own keys (the scenario layer's
//! table of keys does).

#include <stdexcept>
#include <string>

namespace castaway {

class ParameterError : public std::invalid_argument {
 public:
  ParameterError(std::string field, std::string constraint)
      : std::invalid_argument(field + ": " + constraint),
        field_(std::move(field)),
        constraint_(std::move(constraint)) {}
  [[nodiscard]] const std::string& field() const { return field_; }
  [[nodiscard]] const std::string& constraint() const { return constraint_; }

 private:
  std::string field_;
  std::string constraint_;
};

}  // namespace castaway
