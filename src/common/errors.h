// Exceptions for bad user input. Every message names what was wrong (file, field, value) and what
// was expected; internal invariants use assert instead (docs/style.md, practice 3).
#pragma once
#include <stdexcept>
#include <string>

namespace roughvib {

// Base of every error roughvib throws for bad input. The CLI prints what() and exits with 2.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A physical parameter outside its allowed range. what() reads like
//   "eps = 1 (dimensionless) is outside the allowed range 0 <= eps < 1".
class ParameterError : public Error {
 public:
  ParameterError(std::string parameter, double value, std::string unit, std::string rule);
  const std::string& parameter() const { return parameter_; }
  double value() const { return value_; }

 private:
  std::string parameter_;
  double value_;
};

// A configuration file (JSON) that does not match its schema: names the source, the key path,
// the value and the rule broken.
class ConfigError : public Error {
 public:
  ConfigError(const std::string& source, const std::string& key_path, const std::string& message);
  const std::string& key_path() const { return key_path_; }

 private:
  std::string key_path_;
};

// A computation that ran but cannot vouch for its result (a failed post-impact check, a solver
// that did not converge). The CLI prints what() and exits with 1.
class RunFailed : public Error {
 public:
  using Error::Error;
};

}  // namespace roughvib
