// A scene at an operating point, built from values rather than text: what a study or predictor
// sets on a base scene (a file's, or Scene's defaults) at each point, e.g. a campaign's slider
// with the fitted eps and xi at each load and speed, or the paper's scenes at a parameter set.
// Each value is checked with the scene file's own rule for its key (SceneBinding: type, range,
// enum) and the result with Scene::Validate(), so a value out of range is refused with the
// message a scene file or a `--set` would get.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "model/parameters.h"
#include "sim/scene.h"

namespace roughvib::sim {

// Values for scene keys; absent = the base scene's. SI units; the key each one sets is named.
// Every member has an initialiser, so that designated initialisers may name only some. A new key:
// a member here and its line in SceneValuesJson (scene_values.cpp; numbers in kNumberKeys).
struct SceneValues {
  std::optional<BodyKind> body_kind{};                    // body.kind
  std::optional<double> mass_kg{};                        // body.mass_kg
  std::optional<double> width_m{};                        // body.width_m
  std::optional<double> kl{};                             // body.kl
  std::optional<ContactsKind> contacts_kind{};            // contacts.kind
  std::optional<double> kr{};                             // contacts.kr
  std::optional<double> slider_profile_spacing_m{};       // contacts.profile.spacing_m
  std::optional<double> slider_profile_height_range_m{};  // contacts.profile.height_range_m
  std::optional<SurfaceKind> surface_kind{};              // surface.kind
  // surface.xi_deg, given in radians and stored exactly (the key's rule is checked in degrees).
  std::optional<double> xi_rad{};
  std::optional<double> tooth_height_m{};                  // surface.tooth_height_m
  std::optional<double> counter_profile_height_range_m{};  // surface.profile.height_range_m
  std::optional<std::uint64_t> seed{};                     // seed
  std::optional<int> wear_cycles{};                        // wear.cycles
  std::optional<double> load_N{};                          // load_N
  std::optional<double> speed_m_s{};                       // speed_m_s
  std::optional<double> eps{};                             // restitution.normal
  std::optional<double> eps_T{};                           // restitution.tangential
  std::optional<double> friction{};                        // friction
  std::optional<double> duration_s{};                      // duration_s
  std::optional<double> sample_rate_Hz{};                  // output.sample_rate_Hz
  std::optional<std::vector<std::string>> channels{};      // output.channels
  std::optional<bool> impacts{};                           // output.impacts
};

// The closed forms' parameter set as scene values: mass, width, k_l, k_r, xi, load, speed and
// eps_N (the inverse of ClosedFormParameters; kinds, tooth height, friction, duration and
// outputs are the caller's).
SceneValues SliderValues(const model::SliderParameters& p);

// The values as the scene file would state them: a partial scene object, e.g.
// {"load_N": 2, "surface": {"xi_deg": 4}} (xi converted to degrees).
nlohmann::json SceneValuesJson(const SceneValues& values);

// `base` with every value `values` holds. Throws ConfigError "SOURCE with FROM: KEY: ..." (SOURCE
// the base scene's file, or "scene") for a value outside its key's rule or an inconsistent
// result (Scene::Validate), with the parser's own message. The result keeps base.source.
Scene WithValues(const Scene& base, const SceneValues& values, const std::string& from);

}  // namespace roughvib::sim
