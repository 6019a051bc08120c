#include "sim/paper_scenes.h"

#include "sim/scene_values.h"

namespace roughvib::sim {

Scene Section42Ball(const model::SliderParameters& p) {
  SceneValues v = SliderValues(p);
  v.body_kind = BodyKind::kPoint;  // width and k_l unused by a point body
  v.contacts_kind = ContactsKind::kSingle;
  v.surface_kind = SurfaceKind::kSawtooth;
  v.tooth_height_m = 1e-6;
  v.duration_s = 0.01;
  v.channels = std::vector<std::string>{};
  v.impacts = false;
  return WithValues(Scene{}, v, "the paper's Section 4.2 scene");
}

Scene Section43Slider(const model::SliderParameters& p, double mu) {
  SceneValues v = SliderValues(p);
  v.body_kind = BodyKind::kSlider;
  v.contacts_kind = ContactsKind::kPair;
  v.surface_kind = SurfaceKind::kSawtooth;
  v.tooth_height_m = 4e-6;
  v.eps_T = p.eps;
  v.friction = mu;
  v.duration_s = 0.01;
  v.sample_rate_Hz = 2e6;
  return WithValues(Scene{}, v, "the paper's Section 4.3 scene");
}

Scene Section44Rough(const model::SliderParameters& p, double mu, double roughness_scale,
                     int wear_cycles) {
  SceneValues v = SliderValues(p);
  v.body_kind = BodyKind::kSlider;
  v.contacts_kind = ContactsKind::kProfile;
  v.slider_profile_height_range_m = 1e-6 * roughness_scale;
  v.surface_kind = SurfaceKind::kRough;
  v.counter_profile_height_range_m = 2e-6 * roughness_scale;
  v.seed = 20111;  // as examples/scenes/rough-fig11*.json
  v.wear_cycles = wear_cycles;
  v.eps_T = p.eps;
  v.friction = mu;
  v.duration_s = 0.01;
  v.sample_rate_Hz = 2e6;
  v.impacts = false;
  return WithValues(Scene{}, v, "the paper's Section 4.4 scene");
}

}  // namespace roughvib::sim
