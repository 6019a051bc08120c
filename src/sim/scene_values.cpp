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

}  // namespace

SceneValues SliderValues(const model::SliderParameters& p) {
  SceneValues v;
  v.mass_kg = p.mass_kg;
  v.width_m = p.width_m;
  v.kl = p.kl;
  v.kr = p.kr;
  v.xi_rad = p.xi_rad;
  v.load_N = p.load_N;
  v.speed_m_s = p.speed_m_s;
  v.eps = p.eps;
  return v;
}

nlohmann::json SceneValuesJson(const SceneValues& v) {
  nlohmann::json j = nlohmann::json::object();
  Put(j, "/body/kind", v.body_kind, BodyKindNames());
  Put(j, "/body/mass_kg", v.mass_kg);
  Put(j, "/body/width_m", v.width_m);
  Put(j, "/body/kl", v.kl);
  Put(j, "/contacts/kind", v.contacts_kind, ContactsKindNames());
  Put(j, "/contacts/kr", v.kr);
  Put(j, "/contacts/profile/spacing_m", v.slider_profile_spacing_m);
  Put(j, "/contacts/profile/height_range_m", v.slider_profile_height_range_m);
  Put(j, "/surface/kind", v.surface_kind, SurfaceKindNames());
  if (v.xi_rad) j["surface"]["xi_deg"] = model::RadToDeg(*v.xi_rad);
  Put(j, "/surface/tooth_height_m", v.tooth_height_m);
  Put(j, "/surface/profile/height_range_m", v.counter_profile_height_range_m);
  Put(j, "/seed", v.seed);
  Put(j, "/wear/cycles", v.wear_cycles);
  Put(j, "/load_N", v.load_N);
  Put(j, "/speed_m_s", v.speed_m_s);
  Put(j, "/restitution/normal", v.eps);
  Put(j, "/restitution/tangential", v.eps_T);
  Put(j, "/friction", v.friction);
  Put(j, "/duration_s", v.duration_s);
  Put(j, "/output/sample_rate_Hz", v.sample_rate_Hz);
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
