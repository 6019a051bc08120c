#include "common/errors.h"

#include "common/format.h"

namespace roughvib {

ParameterError::ParameterError(std::string parameter, double value, std::string unit,
                               std::string rule)
    : Error(parameter + " = " + FormatNumber(value, 12) + (unit.empty() ? "" : " " + unit) +
            " is outside the allowed range " + rule),
      parameter_(std::move(parameter)),
      value_(value) {}

ConfigError::ConfigError(const std::string& source, const std::string& key_path,
                         const std::string& message)
    : Error(source + ": " + (key_path.empty() ? std::string("(top level)") : key_path) + ": " +
            message),
      key_path_(key_path) {}

}  // namespace roughvib
