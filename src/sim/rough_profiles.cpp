// Section 4.4's profiles of a rough scene: generated from the scene seed, or read from files.
#include <memory>
#include <sstream>

#include "common/errors.h"
#include "io/profile.h"
#include "sim/rough.h"

namespace roughvib::sim {

Profile GenerateFromSpec(const ProfileSpec& spec, std::uint64_t seed) {
  ProfileGeneratorOptions o;
  o.kind = spec.generator == ProfileSource::kSlopeLimited ? ProfileGenerator::kSlopeLimited
                                                          : ProfileGenerator::kUniform;
  o.points = spec.points;
  o.spacing_m = spec.spacing_m;
  o.half_range_m = spec.height_range_m;
  o.max_slope_deg = spec.max_slope_deg;
  return GenerateProfile(o, seed);
}

namespace {
std::shared_ptr<const Profile> Realise(const ProfileSpec& spec, std::uint64_t seed) {
  if (spec.generator != ProfileSource::kFile)
    return std::make_shared<const Profile>(GenerateFromSpec(spec, seed));
  const io::ProfileTrace t = io::ReadProfile(spec.file.value_or(""));
  auto p = std::make_shared<Profile>();
  p->spacing_m = t.spacing_m;
  p->height_m = t.height_m;
  p->origin = spec.file.value_or("");
  return p;
}
}  // namespace

RoughProfiles RealiseProfiles(const Scene& s) {
  RoughProfiles r;
  r.slider =
      s.slider_profile ? s.slider_profile : Realise(s.contacts.profile, DeriveSeed(s.seed, 0, 0));
  r.counter =
      s.counter_profile ? s.counter_profile : Realise(s.surface.profile, DeriveSeed(s.seed, 0, 1));
  const std::string src = s.source.empty() ? "scene" : s.source;
  if (r.slider->height_m.size() < 2)
    throw ConfigError(src, "contacts.profile", "the slider profile needs at least 2 points");
  if (r.counter->height_m.size() < 3)
    throw ConfigError(src, "surface.profile", "the counter surface needs at least 3 points");
  const double ls = r.slider->spacing_m * static_cast<double>(r.slider->height_m.size() - 1);
  const double lc = r.counter->spacing_m * static_cast<double>(r.counter->height_m.size());
  if (!(ls < lc)) {
    std::ostringstream m;
    m << "the slider profile (" << r.slider->origin << ") is " << ls
      << " m long, not shorter than the periodic counter surface (" << r.counter->origin << ", "
      << lc << " m)";
    throw ConfigError(src, "contacts.profile", m.str());
  }
  return r;
}

}  // namespace roughvib::sim
