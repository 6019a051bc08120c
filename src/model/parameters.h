// The validated parameter set of the closed-form models (paper Sections 2, 3 and 6).
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "common/config_fwd.h"

namespace roughvib::model {

// Slider, load and counter-surface parameters, SI units. No defaults: every value is physics the
// user must state (or take from a preset). Call Validate() before use.
struct SliderParameters {
  double mass_kg = 0;    // m > 0, slider mass
  double load_N = 0;     // F > 0, constant downward load on the centre of mass
  double speed_m_s = 0;  // v_s > 0, sliding speed of the counter surface
  double xi_rad = 0;     // 0 < xi < pi/2, sawtooth (roughness) angle; Eq. (1)
  double eps = 0;        // 0 <= eps < 1, Poisson coefficient of restitution; Eq. (5)
  double kl = 0;         // k_l = l/w >= 0, slider height over width; Eq. (22)
  double kr = 0;         // 0 <= k_r = r/w <= 0.5, contact offset over width; Eq. (22)
  double width_m = 0;    // w > 0, slider width (no influence on frequencies, Eq. (28))

  // Throws ParameterError naming the first parameter outside its range (value, unit, rule).
  void Validate() const;
  // The same checks, all of them: one message per violated rule (empty when valid).
  std::vector<std::string> Violations() const;

  double xi_deg() const;
  double height_m() const { return kl * width_m; }          // l
  double contact_offset_m() const { return kr * width_m; }  // r
  double inertia_kg_m2() const;                             // J = m (w^2 + l^2) / 12
};

double DegToRad(double deg);
double RadToDeg(double rad);

// Named parameter sets of the paper.
//   paper-table1            Table 1 as printed (m = 2e-5 kg)
//   paper-table1-corrected  Table 1 with m = 4e-5 kg, the reading that reproduces every number of
//                           Sections 4.2-4.3 and Table 2 (shared/docs/physics-notes.md)
//   paper-experiment        Section 6 (m = 2 g, F = 0.45 N, v_s = 16 m/s, xi = 2 deg, eps = 0.1,
//                           k_l = 0.2, k_r = 0.25, w = 10.9 mm)
// Throws roughvib::Error for an unknown name, listing the known ones.
SliderParameters Preset(std::string_view name);
std::vector<std::string> PresetNames();

// JSON layout of a parameter file (data_schema/params.schema.json): keys mass_kg, load_N,
// speed_m_s, xi_deg, eps, kl, kr, width_m; optional "preset" to start from, "$schema" and
// "comment". Unknown keys, wrong types and out-of-range values throw ConfigError naming `source`
// and the key.
SliderParameters ParametersFromJson(const nlohmann::json& j, const std::string& source);
nlohmann::json ParametersToJson(const SliderParameters& p);  // same layout, xi in degrees
nlohmann::json ParametersJsonSchema();
// The description ParametersFromJson checks against (the schema without its anyOf).
config::ObjectSpec ParametersSpec();

}  // namespace roughvib::model
