// What to fit (a fit spec, data_schema/fitspec.schema.json): the series, the model, which of the
// parameters eps, xi_deg, kr, scale are free, fixed or given a prior, bounds, loss and options.
// Options in, FitResult out (docs/style.md practice 2). Every field is also a CLI flag.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "fit/frequency_model.h"
#include "fit/series.h"

#include "common/config_fwd.h"

namespace roughvib::fit {

// The fit parameters, in user units at the edges:
//   eps     Poisson coefficient of restitution, 0 <= eps < 1 (Eq. (5))
//   xi_deg  sawtooth angle in degrees, 0 < xi < 45 (Eq. (1)); "xi" is accepted as an alias
//   kr      contact offset over width, 0 <= kr <= 0.5 (Eq. (23)); default: each series' slider
//   value scale   dimensionless frequency scale (> 0) multiplying the model; default fixed at 1
enum class Parameter { kEps, kXiDeg, kKr, kScale };
const config::EnumNames<Parameter>& ParameterNames();  // eps, xi_deg, kr, scale: the one list
// Maps "xi" to "xi_deg"; throws roughvib::Error for a name that is not a parameter.
std::string CanonicalParameterName(const std::string& name);

struct Prior {
  double mean = 0;   // user unit of the parameter
  double sigma = 0;  // > 0
};

enum class LossKind { kSquared, kHuber, kCauchy };
struct Loss {
  LossKind kind = LossKind::kSquared;
  double scale = 1;  // > 0, in units of the normalised residual (f - f_model) / frequency_sigma
};
// "squared" | "huber:S" | "cauchy:S" (S defaults to 1). Throws roughvib::Error.
Loss ParseLoss(const std::string& text);
std::string LossName(const Loss& l);

// kAbsolute: the sigmas are the true standard uncertainties (default: the spectral module's
// frequency_sigma_Hz are). kScaled: the covariance and the profile threshold are multiplied by
// the reduced chi-square, as when sigmas are only relative weights (needs dof > 0).
enum class SigmaMode { kAbsolute, kScaled };

struct FitOptions {
  std::string name;  // label of the fit in reports
  std::string comment;
  std::vector<std::string> series;  // series files (relative paths: to the spec's folder)
  SeriesFormat series_format = SeriesFormat::kAuto;
  Slider slider;                       // fills what the series files lack
  ModelKind model = ModelKind::kEq40;  // the paper compares measurements with Eq. (40)
  std::vector<std::string> free;       // canonical names
  std::map<std::string, double> fixed;
  std::map<std::string, Prior> priors;                      // a prior makes the parameter free
  std::map<std::string, double> initial;                    // starting values of free parameters
  std::map<std::string, std::pair<double, double>> bounds;  // narrower than the physical range
  Loss loss;
  SigmaMode sigma_mode = SigmaMode::kAbsolute;
  bool errors_in_variables = true;  // fit true load/speed where load/speed sigmas are given
  bool profile = true;              // profile-likelihood 95% intervals (else covariance only)
  double confidence_threshold = 3.841458820694124;  // chi-square(1) 95% quantile

  // Throws roughvib::Error naming the field, value and rule for the first problem found:
  // unknown names, a parameter both free and fixed, eps or xi neither free nor fixed, a fixed or
  // initial value outside its bounds, a prior with sigma <= 0 or on a fixed parameter, bounds
  // outside the physical range or empty, loss scale <= 0.
  void Validate() const;
};

// Physical range of a parameter in user units: {lower, upper, lower_exclusive, upper_exclusive}.
struct Range {
  double lower, upper;
  bool lower_exclusive, upper_exclusive;
};
Range PhysicalRange(const std::string& canonical_name);
std::string UnitOf(const std::string& canonical_name);  // "deg" for xi_deg, "" otherwise

// Parses a fit spec; relative series paths are resolved against `base_dir`. Strict: unknown keys
// throw ConfigError naming `source` and the key path; then Validate().
FitOptions FitOptionsFromJson(const nlohmann::json& j, const std::string& source,
                              const std::string& base_dir);
// Every key of the spec but series_format (how the series files were read).
nlohmann::json FitOptionsToJson(const FitOptions& o);
// The fit spec's layout (data_schema/fitspec.schema.json): parses, writes and documents.
const config::Binding<FitOptions>& FitSpecBinding();
const config::EnumNames<ModelKind>& ModelKindNames();  // eq8, eq28, eq40

}  // namespace roughvib::fit
