#include "sim/scene.h"

#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

#include "common/config.h"
#include "common/errors.h"
#include "model/parameters.h"

namespace roughvib::sim {

namespace {

using config::Field;
using config::ObjectSpec;
using config::Type;

struct Range {
  std::optional<double> min, max;
  bool min_exclusive = false, max_exclusive = false;
};

Field Num(const char* key, const char* unit, const char* description, Range r,
          nlohmann::json def = nullptr) {
  Field f;
  f.key = key;
  f.type = Type::kNumber;
  f.unit = unit;
  f.description = description;
  f.minimum = r.min;
  f.maximum = r.max;
  f.exclusive_minimum = r.min_exclusive;
  f.exclusive_maximum = r.max_exclusive;
  f.required = def.is_null();
  f.default_value = std::move(def);
  return f;
}

Field Enum(const char* key, const char* description, std::vector<std::string> values,
           nlohmann::json def = nullptr) {
  Field f;
  f.key = key;
  f.type = Type::kString;
  f.description = description;
  f.enum_values = std::move(values);
  f.required = def.is_null();
  f.default_value = std::move(def);
  return f;
}

Field Obj(const char* key, const char* description, std::shared_ptr<ObjectSpec> spec,
          bool required = true) {
  Field f;
  f.key = key;
  f.type = Type::kObject;
  f.description = description;
  f.object = std::move(spec);
  f.required = required;
  return f;
}

const Range kPositive{0.0, std::nullopt, true, false};
const Range kNonNegative{0.0, std::nullopt, false, false};

Field Str(const char* key, const char* description, nlohmann::json def) {
  Field f;
  f.key = key;
  f.type = Type::kString;
  f.description = description;
  f.required = false;
  f.default_value = std::move(def);
  return f;
}

Field Int(const char* key, const char* description, double min, nlohmann::json def) {
  Field f;
  f.key = key;
  f.type = Type::kInteger;
  f.description = description;
  f.minimum = min;
  f.required = false;
  f.default_value = std::move(def);
  return f;
}

// A rough profile (Section 4.4), generated or read; defaults differ for slider and counter.
std::shared_ptr<ObjectSpec> ProfileObjSpec(const char* what, int points, double spacing,
                                           double range, double max_slope) {
  auto p = std::make_shared<ObjectSpec>();
  p->description = std::string("Rough profile of the ") + what +
                   " (Section 4.4): generated from the scene seed, or read from a file.";
  p->fields = {
      Enum("generator",
           "uniform: independent heights uniform in +-height_range_m; slope-limited: a bounded "
           "random walk whose neighbour slope stays within +-max_slope_deg; file: read `file`.",
           {"uniform", "slope-limited", "file"}, "uniform"),
      Int("points", "Number of profile points (generated).", 3, points),
      Num("spacing_m", "m", "Distance between neighbouring points (generated).", kPositive, spacing),
      Num("height_range_m", "m", "Heights within [-height_range_m, height_range_m] (generated).",
          kPositive, range),
      Num("max_slope_deg", "deg", "Largest neighbour slope (slope-limited).", {0.0, 90.0, true, true},
          max_slope),
      Str("file", "Profilometer trace (generator file): CSV position_m,height_m or HDF5 "
                  "/position_m, /height_m (data_schema/profile.md); relative to the scene file.",
          ""),
  };
  return p;
}

const ObjectSpec& Spec() {
  static const ObjectSpec spec = [] {
    auto body = std::make_shared<ObjectSpec>();
    body->description = "The rigid body: a 1-dof point mass or a 2-dof slider (x, phi).";
    body->fields = {
        Enum("kind", "point: 1-dof vertical x; slider: 2-dof (x, phi), Fig. 2.", {"point", "slider"}),
        Num("mass_kg", "kg", "Mass m.", kPositive),
        Num("width_m", "m", "Slider width w (slider only).", kPositive, 0.01),
        Num("kl", "", "Slider height over width k_l = l/w (slider only).", kNonNegative, 0.2),
    };
    auto contacts = std::make_shared<ObjectSpec>();
    contacts->description = "Contact points of the body.";
    contacts->fields = {
        Enum("kind", "single: the body's point; pair: two points at +-r, l/2 below the CoM; "
                     "profile: a rough contact shape of many points l/2 below the CoM (Sec. 4.4).",
             {"single", "pair", "profile"}),
        Num("kr", "", "Contact offset over width k_r = r/w (pair only).", {0.0, 0.5}, 0.25),
    };
    contacts->fields.push_back(Obj("profile", "The slider's rough contact shape (profile only).",
                                   ProfileObjSpec("slider", 400, 25e-6, 1e-6, 1.56), false));
    auto surface = std::make_shared<ObjectSpec>();
    surface->description = "The counter surface, moving horizontally at speed_m_s.";
    surface->fields = {
        Enum("kind",
             "ideal: Fig. 1c, every impact at the same height with the surface moving up at "
             "v_v = v_s tan(xi); sawtooth: ramps of angle xi and height tooth_height_m (Fig. 3).",
             {"ideal", "sawtooth", "rough", "profile"}),
        Num("xi_deg", "deg", "Sawtooth angle xi (rough/profile: the closed-form initial state only).",
            {0.0, 90.0, true, true}),
        Num("tooth_height_m", "m", "Sawtooth height (sawtooth only).", kPositive, 1e-6),
        Num("phase_m", "m", "Sawtooth offset along the surface at t = 0.", {}, 0.0),
    };
    surface->fields.push_back(Obj("profile",
                                  "rough: the generated periodic counter surface; profile: its "
                                  "measured trace (generator file), closed periodically.",
                                  ProfileObjSpec("counter surface", 10000, 22e-6, 2e-6, 2.25), false));
    auto restitution = std::make_shared<ObjectSpec>();
    restitution->description = "Poisson coefficients of restitution (Section 4.1).";
    restitution->fields = {
        Num("normal", "", "eps_N: expansion impulse = eps_N x compression impulse.", {0.0, 1.0, false, true}),
        Num("tangential", "", "eps_T: tangential Poisson coefficient.", {0.0, 1.0}, 0.0),
    };
    auto initial = std::make_shared<ObjectSpec>();
    initial->description =
        "Initial state: the closed-form steady state just after an impact (steady), or explicit.";
    initial->fields = {
        Enum("kind", "steady | explicit", {"steady", "explicit"}, "steady"),
        Num("x_m", "m", "Initial x (explicit).", {}, 0.0),
        Num("phi_rad", "rad", "Initial phi (explicit).", {}, 0.0),
        Num("xdot_m_s", "m/s", "Initial xdot (explicit).", {}, 0.0),
        Num("phidot_rad_s", "rad/s", "Initial phidot (explicit).", {}, 0.0),
    };
    auto numerics = std::make_shared<ObjectSpec>();
    numerics->description = "Accuracy knobs; `roughvib convergence` shows what each costs.";
    Field max_impacts;
    max_impacts.key = "max_impacts";
    max_impacts.type = Type::kInteger;
    max_impacts.description = "Impact budget; reaching it ends the run with regime impact-budget.";
    max_impacts.minimum = 1;
    max_impacts.required = false;
    max_impacts.default_value = 50'000'000;
    numerics->fields = {
        Enum("flight", "exact: closed-form ballistic flight; rk4: fourth-order Runge-Kutta steps.",
             {"exact", "rk4"}, "exact"),
        Enum("events",
             "exact: contact time to machine precision; tolerance: steps halved until the "
             "penetration is within penetration_tolerance_m (the paper's method).",
             {"exact", "tolerance"}, "exact"),
        Num("rk4_step_s", "s", "RK4 (and tolerance-event) step.", kPositive, 1e-7),
        Num("penetration_tolerance_m", "m", "Allowed interpenetration for tolerance events.",
            kPositive, 1e-8),
        Num("contact_tolerance_m", "m", "Gap below which a contact point counts as closed.",
            kPositive, 1e-12),
        max_impacts,
    };
    auto output = std::make_shared<ObjectSpec>();
    output->description = "What to write; unrequested outputs are never computed.";
    Field channels;
    channels.key = "channels";
    channels.type = Type::kArray;
    channels.item_type = Type::kString;
    channels.description = "Time-series channels: any of x, phi, xdot, phidot.";
    channels.required = false;
    channels.default_value = {"x", "phi", "xdot", "phidot"};
    Field impacts;
    impacts.key = "impacts";
    impacts.type = Type::kBoolean;
    impacts.description = "Write the impact log (time, contact, impulses, LCP size, pivots).";
    impacts.required = false;
    impacts.default_value = true;
    output->fields = {Num("sample_rate_Hz", "Hz", "Time-series sample rate.", kPositive, 2e6),
                      channels, impacts};

    ObjectSpec s;
    s.title = "roughvib scene";
    s.description = "One simulation of Section 4 of the paper: body, contacts, counter surface, "
                    "loads, impact laws, numerics and outputs.";
    Field schema_key;
    schema_key.key = "$schema";
    schema_key.type = Type::kString;
    schema_key.required = false;
    Field comment;
    comment.key = "comment";
    comment.type = Type::kString;
    comment.required = false;
    s.fields = {
        schema_key,
        comment,
        Obj("body", "The rigid body.", body),
        Obj("contacts", "Its contact points.", contacts),
        Obj("surface", "The counter surface.", surface),
        Num("load_N", "N", "Constant load F on the centre of mass.", kPositive),
        Num("speed_m_s", "m/s", "Sliding speed v_s.", kPositive),
        Obj("restitution", "Coefficients of restitution.", restitution),
        Num("friction", "", "Coulomb friction coefficient mu (0 builds no tangential unknowns).",
            kNonNegative, 0.0),
        Num("duration_s", "s", "Simulated time T_sim.", kPositive),
        Obj("initial", "Initial state.", initial, false),
        Obj("numerics", "Accuracy knobs.", numerics, false),
        Obj("output", "Outputs.", output, false),
    };
    {
      Field seed;
      seed.key = "seed";
      seed.type = Type::kInteger;
      seed.description = "Seed of the rough profiles (and of an ensemble's realisations).";
      seed.minimum = 0;
      seed.maximum = 9007199254740992.0;  // 2^53: exact in JSON numbers
      seed.required = false;
      seed.default_value = 1;
      s.fields.push_back(seed);
      auto wear = std::make_shared<ObjectSpec>();
      wear->description = "Run-in wear, Eq. (39), after each cycle of duration_s (Section 4.4.1).";
      wear->fields = {
          Int("cycles", "Wear cycles after the initial run (the paper: about 20).", 0, 0),
          Num("u_max_m", "m", "Eq. (39)'s u_Max: recession of the most loaded point per cycle.",
              kPositive, 2e-6),
          Num("steady_tolerance", "",
              "Steady shape when the rms of a cycle's recession minus its least-squares line, "
              "over the worn points, is below this fraction of u_max_m.",
              kPositive, 0.1),
      };
      s.fields.push_back(Obj("wear", "Run-in wear (rough scenes).", wear, false));
    }
    return s;
  }();
  return spec;
}

// Value of key in j, or the field's documented default.
double Get(const nlohmann::json& j, const ObjectSpec& spec, const char* key) {
  if (j.contains(key)) return j[key].get<double>();
  return spec.Find(key)->default_value.get<double>();
}
std::string GetS(const nlohmann::json& j, const ObjectSpec& spec, const char* key) {
  if (j.contains(key)) return j[key].get<std::string>();
  return spec.Find(key)->default_value.get<std::string>();
}
const ObjectSpec& Sub(const char* key) { return *Spec().Find(key)->object; }

}  // namespace

void Scene::Validate() const {
  const std::string src = source.empty() ? "scene" : source;
  if (body.kind == BodyKind::kPoint && contacts.kind == ContactsKind::kPair)
    throw ConfigError(src, "contacts.kind",
                      "\"pair\" needs body.kind \"slider\" (a point mass has one contact point)");
  if (body.kind == BodyKind::kSlider && contacts.kind == ContactsKind::kSingle)
    throw ConfigError(src, "contacts.kind",
                      "a slider has two contact points: use \"pair\" (or body.kind \"point\")");
  for (const auto& c : output.channels) {
    if (c != "x" && c != "phi" && c != "xdot" && c != "phidot")
      throw ConfigError(src, "output.channels", "unknown channel \"" + c + "\" (x, phi, xdot, phidot)");
  }
  const bool rough_surface =
      surface.kind == SurfaceKind::kRough || surface.kind == SurfaceKind::kProfile;
  if (contacts.kind == ContactsKind::kProfile) {
    if (body.kind != BodyKind::kSlider)
      throw ConfigError(src, "contacts.kind", "\"profile\" needs body.kind \"slider\"");
    if (!rough_surface)
      throw ConfigError(src, "surface.kind",
                        "a profile contact shape runs on a \"rough\" or \"profile\" counter surface");
    if (numerics.flight != FlightMethod::kExact)
      throw ConfigError(src, "numerics.flight",
                        "rough scenes build only the exact ballistic flight (RK4 is exact for it)");
    if (contacts.profile.generator == "file" && contacts.profile.file.empty())
      throw ConfigError(src, "contacts.profile.file", "generator \"file\" needs a file name");
  } else if (rough_surface) {
    throw ConfigError(src, "contacts.kind",
                      "a rough counter surface needs contacts.kind \"profile\" (Section 4.4)");
  }
  if (surface.kind == SurfaceKind::kProfile && surface.profile.generator != "file")
    throw ConfigError(src, "surface.profile.generator",
                      "surface.kind \"profile\" is a measured trace: use generator \"file\"");
  if (surface.kind == SurfaceKind::kRough && surface.profile.generator == "file")
    throw ConfigError(src, "surface.kind", "a profile read from a file is surface.kind \"profile\"");
  if (surface.kind == SurfaceKind::kProfile && surface.profile.file.empty())
    throw ConfigError(src, "surface.profile.file", "surface.kind \"profile\" needs a file name");
  if (numerics.flight == FlightMethod::kRk4 && numerics.rk4_step_s > duration_s)
    throw ConfigError(src, "numerics.rk4_step_s", "step longer than duration_s");
}

Scene SceneFromJson(nlohmann::json j, const std::string& source,
                    const std::vector<std::string>& overrides) {
  for (const auto& o : overrides) config::ApplyOverride(j, o, source + " (--set " + o + ")");
  Spec().Check(j, source);
  Scene s;
  s.source = source;
  const auto& jb = j["body"];
  s.body.kind = jb["kind"] == "point" ? BodyKind::kPoint : BodyKind::kSlider;
  s.body.mass_kg = Get(jb, Sub("body"), "mass_kg");
  s.body.width_m = Get(jb, Sub("body"), "width_m");
  s.body.kl = Get(jb, Sub("body"), "kl");
  const auto& jc = j["contacts"];
  s.contacts.kind = jc["kind"] == "single" ? ContactsKind::kSingle
                    : jc["kind"] == "pair"   ? ContactsKind::kPair
                                             : ContactsKind::kProfile;
  s.contacts.kr = Get(jc, Sub("contacts"), "kr");
  const auto& js = j["surface"];
  s.surface.kind = js["kind"] == "ideal"      ? SurfaceKind::kIdeal
                   : js["kind"] == "sawtooth" ? SurfaceKind::kSawtooth
                   : js["kind"] == "rough"    ? SurfaceKind::kRough
                                              : SurfaceKind::kProfile;
  s.surface.xi_rad = model::DegToRad(Get(js, Sub("surface"), "xi_deg"));
  s.surface.tooth_height_m = Get(js, Sub("surface"), "tooth_height_m");
  s.surface.phase_m = Get(js, Sub("surface"), "phase_m");
  s.load_N = j["load_N"].get<double>();
  s.speed_m_s = j["speed_m_s"].get<double>();
  const auto& jr = j["restitution"];
  s.restitution.normal = Get(jr, Sub("restitution"), "normal");
  s.restitution.tangential = Get(jr, Sub("restitution"), "tangential");
  s.friction = Get(j, Spec(), "friction");
  s.duration_s = j["duration_s"].get<double>();
  const nlohmann::json empty = nlohmann::json::object();
  const auto& ji = j.contains("initial") ? j["initial"] : empty;
  s.initial.kind = GetS(ji, Sub("initial"), "kind") == "steady" ? InitialKind::kSteady
                                                                : InitialKind::kExplicit;
  s.initial.x_m = Get(ji, Sub("initial"), "x_m");
  s.initial.phi_rad = Get(ji, Sub("initial"), "phi_rad");
  s.initial.xdot_m_s = Get(ji, Sub("initial"), "xdot_m_s");
  s.initial.phidot_rad_s = Get(ji, Sub("initial"), "phidot_rad_s");
  const auto& jn = j.contains("numerics") ? j["numerics"] : empty;
  s.numerics.flight = GetS(jn, Sub("numerics"), "flight") == "exact" ? FlightMethod::kExact
                                                                    : FlightMethod::kRk4;
  s.numerics.events = GetS(jn, Sub("numerics"), "events") == "exact" ? EventMethod::kExact
                                                                    : EventMethod::kTolerance;
  s.numerics.rk4_step_s = Get(jn, Sub("numerics"), "rk4_step_s");
  s.numerics.penetration_tolerance_m = Get(jn, Sub("numerics"), "penetration_tolerance_m");
  s.numerics.contact_tolerance_m = Get(jn, Sub("numerics"), "contact_tolerance_m");
  s.numerics.max_impacts = jn.contains("max_impacts") ? jn["max_impacts"].get<long>() : 50'000'000;
  const auto& jo = j.contains("output") ? j["output"] : empty;
  s.output.sample_rate_Hz = Get(jo, Sub("output"), "sample_rate_Hz");
  {
    // Rough profiles; file names relative to the scene file's folder.
    std::string dir;
    if (const auto slash = source.rfind('/'); slash != std::string::npos) dir = source.substr(0, slash + 1);
    auto profile = [&](const nlohmann::json& parent, const ObjectSpec& parent_spec, ProfileSpec& p) {
      const ObjectSpec& ps = *parent_spec.Find("profile")->object;
      const auto& jp = parent.contains("profile") ? parent["profile"] : empty;
      p.generator = GetS(jp, ps, "generator");
      p.points = jp.contains("points") ? jp["points"].get<int>() : ps.Find("points")->default_value.get<int>();
      p.spacing_m = Get(jp, ps, "spacing_m");
      p.height_range_m = Get(jp, ps, "height_range_m");
      p.max_slope_deg = Get(jp, ps, "max_slope_deg");
      p.file = GetS(jp, ps, "file");
      if (!p.file.empty() && p.file[0] != '/') p.file = dir + p.file;
    };
    profile(jc, Sub("contacts"), s.contacts.profile);
    profile(js, Sub("surface"), s.surface.profile);
    s.seed = j.contains("seed") ? j["seed"].get<std::uint64_t>() : 1;
    const auto& jw = j.contains("wear") ? j["wear"] : empty;
    s.wear.cycles = jw.contains("cycles") ? jw["cycles"].get<int>() : 0;
    s.wear.u_max_m = Get(jw, Sub("wear"), "u_max_m");
    s.wear.steady_tolerance = Get(jw, Sub("wear"), "steady_tolerance");
  }
  if (jo.contains("channels")) s.output.channels = jo["channels"].get<std::vector<std::string>>();
  if (jo.contains("impacts")) s.output.impacts = jo["impacts"].get<bool>();
  s.Validate();
  return s;
}

model::SliderParameters ClosedFormParameters(const Scene& scene) {
  model::SliderParameters p;
  p.mass_kg = scene.body.mass_kg;
  p.load_N = scene.load_N;
  p.speed_m_s = scene.speed_m_s;
  p.xi_rad = scene.surface.xi_rad;
  p.eps = scene.restitution.normal;
  p.kl = scene.body.kl;
  p.kr = scene.body.kind == BodyKind::kSlider ? scene.contacts.kr : 0.0;
  p.width_m = scene.body.width_m;
  return p;
}

Scene SliderScene(const model::SliderParameters& p, ContactsKind contacts, SurfaceKind surface) {
  Scene s;
  s.body.kind = BodyKind::kSlider;
  s.body.mass_kg = p.mass_kg;
  s.body.width_m = p.width_m;
  s.body.kl = p.kl;
  s.contacts.kind = contacts;
  s.contacts.kr = p.kr;
  s.surface.kind = surface;
  s.surface.xi_rad = p.xi_rad;
  s.load_N = p.load_N;
  s.speed_m_s = p.speed_m_s;
  s.restitution.normal = p.eps;
  return s;
}

Scene ReadScene(const std::string& path, const std::vector<std::string>& overrides) {
  return SceneFromJson(config::ReadJsonFile(path), path, overrides);
}

nlohmann::json SceneToJson(const Scene& s) {
  nlohmann::json j;
  j["body"] = {{"kind", s.body.kind == BodyKind::kPoint ? "point" : "slider"},
               {"mass_kg", s.body.mass_kg},
               {"width_m", s.body.width_m},
               {"kl", s.body.kl}};
  j["contacts"] = {{"kind", s.contacts.kind == ContactsKind::kSingle ? "single"
                            : s.contacts.kind == ContactsKind::kPair ? "pair"
                                                                     : "profile"},
                   {"kr", s.contacts.kr}};
  j["surface"] = {{"kind", s.surface.kind == SurfaceKind::kIdeal      ? "ideal"
                           : s.surface.kind == SurfaceKind::kSawtooth ? "sawtooth"
                           : s.surface.kind == SurfaceKind::kRough    ? "rough"
                                                                      : "profile"},
                  {"xi_deg", model::RadToDeg(s.surface.xi_rad)},
                  {"tooth_height_m", s.surface.tooth_height_m},
                  {"phase_m", s.surface.phase_m}};
  j["load_N"] = s.load_N;
  j["speed_m_s"] = s.speed_m_s;
  j["restitution"] = {{"normal", s.restitution.normal}, {"tangential", s.restitution.tangential}};
  j["friction"] = s.friction;
  j["duration_s"] = s.duration_s;
  j["initial"] = {{"kind", s.initial.kind == InitialKind::kSteady ? "steady" : "explicit"},
                  {"x_m", s.initial.x_m},
                  {"phi_rad", s.initial.phi_rad},
                  {"xdot_m_s", s.initial.xdot_m_s},
                  {"phidot_rad_s", s.initial.phidot_rad_s}};
  j["numerics"] = {{"flight", s.numerics.flight == FlightMethod::kExact ? "exact" : "rk4"},
                   {"events", s.numerics.events == EventMethod::kExact ? "exact" : "tolerance"},
                   {"rk4_step_s", s.numerics.rk4_step_s},
                   {"penetration_tolerance_m", s.numerics.penetration_tolerance_m},
                   {"contact_tolerance_m", s.numerics.contact_tolerance_m},
                   {"max_impacts", s.numerics.max_impacts}};
  if (s.rough()) {
    auto pj = [](const ProfileSpec& p) {
      nlohmann::json o = {{"generator", p.generator}, {"points", p.points},
                          {"spacing_m", p.spacing_m}, {"height_range_m", p.height_range_m},
                          {"max_slope_deg", p.max_slope_deg}};
      if (!p.file.empty()) o["file"] = p.file;
      return o;
    };
    j["contacts"]["profile"] = pj(s.contacts.profile);
    j["surface"]["profile"] = pj(s.surface.profile);
    j["seed"] = s.seed;
    j["wear"] = {{"cycles", s.wear.cycles},
                 {"u_max_m", s.wear.u_max_m},
                 {"steady_tolerance", s.wear.steady_tolerance}};
  }
  j["output"] = {{"sample_rate_Hz", s.output.sample_rate_Hz},
                 {"channels", s.output.channels},
                 {"impacts", s.output.impacts}};
  return j;
}

nlohmann::json SceneJsonSchema() {
  nlohmann::json s = Spec().JsonSchema();
  s["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  s["$id"] = "https://roughvib.invalid/schema/scene.schema.json";
  return s;
}

}  // namespace roughvib::sim
