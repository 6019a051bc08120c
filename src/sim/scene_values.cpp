#include "sim/scene_values.h"

#include <memory>

#include "common/binding.h"
#include "common/config.h"

namespace roughvib::sim {

namespace {

// The scene file's layout with every key optional: each key's rules (type, range, enum), without
// asking for the keys a set of values does not touch.
config::ObjectSpec AllOptional(config::ObjectSpec spec) {
  for (auto& f : spec.fields) {
    f.required = false;
    if (f.object) f.object = std::make_shared<const config::ObjectSpec>(AllOptional(*f.object));
  }
  return spec;
}

const config::ObjectSpec& PartialSceneSpec() {
  static const config::ObjectSpec spec = AllOptional(SceneBinding().Spec());
  return spec;
}

template <typename V>
void Put(nlohmann::json& j, const char* pointer, const std::optional<V>& v) {
  if (v) j[nlohmann::json::json_pointer(pointer)] = *v;
}

template <typename E>
void Put(nlohmann::json& j, const char* pointer, const std::optional<E>& v,
         const config::EnumNames<E>& names) {
  if (v) j[nlohmann::json::json_pointer(pointer)] = names.Name(*v);
}

// The scene key (as a JSON pointer) of each number (xi apart: the file states it in degrees).
struct NumberKey {
  const char* pointer;
  std::optional<double> SceneValues::*value;
};
constexpr NumberKey kNumberKeys[] = {
    {"/body/mass_kg", &SceneValues::mass_kg},
    {"/body/width_m", &SceneValues::width_m},
    {"/body/kl", &SceneValues::kl},
    {"/contacts/kr", &SceneValues::kr},
    {"/contacts/profile/spacing_m", &SceneValues::slider_profile_spacing_m},
    {"/contacts/profile/height_range_m", &SceneValues::slider_profile_height_range_m},
    {"/surface/tooth_height_m", &SceneValues::tooth_height_m},
    {"/surface/profile/height_range_m", &SceneValues::counter_profile_height_range_m},
    {"/load_N", &SceneValues::load_N},
    {"/speed_m_s", &SceneValues::speed_m_s},
    {"/restitution/normal", &SceneValues::eps},
    {"/restitution/tangential", &SceneValues::eps_T},
    {"/friction", &SceneValues::friction},
    {"/duration_s", &SceneValues::duration_s},
    {"/output/sample_rate_Hz", &SceneValues::sample_rate_Hz}};

}  // namespace

SceneValues SliderValues(const model::SliderParameters& p) {
  return {.mass_kg = p.mass_kg,
          .width_m = p.width_m,
          .kl = p.kl,
          .kr = p.kr,
          .xi_rad = p.xi_rad,
          .load_N = p.load_N,
          .speed_m_s = p.speed_m_s,
          .eps = p.eps};
}

nlohmann::json SceneValuesJson(const SceneValues& v) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [pointer, value] : kNumberKeys) Put(j, pointer, v.*value);
  if (v.xi_rad) j["surface"]["xi_deg"] = model::RadToDeg(*v.xi_rad);
  Put(j, "/body/kind", v.body_kind, BodyKindNames());
  Put(j, "/contacts/kind", v.contacts_kind, ContactsKindNames());
  Put(j, "/surface/kind", v.surface_kind, SurfaceKindNames());
  Put(j, "/seed", v.seed);
  Put(j, "/wear/cycles", v.wear_cycles);
  Put(j, "/output/channels", v.channels);
  Put(j, "/output/impacts", v.impacts);
  return j;
}

Scene WithValues(const Scene& base, const SceneValues& values, const std::string& from) {
  const std::string source =
      (base.source.empty() ? std::string("scene") : base.source) + " with " + from;
  nlohmann::json part = SceneValuesJson(values);
  PartialSceneSpec().Check(part, source);  // the parser's rule and message for each key
  // xi is stored as given: the file's degrees would round-trip through RadToDeg, DegToRad.
  if (values.xi_rad) part["surface"].erase("xi_deg");
  Scene s = base;
  SceneBinding().Fill(part, s, {source, ""});
  if (values.xi_rad) s.surface.xi_rad = *values.xi_rad;
  s.source = source;  // Validate's messages name where the values came from
  s.Validate();
  s.source = base.source;
  return s;
}

}  // namespace roughvib::sim
