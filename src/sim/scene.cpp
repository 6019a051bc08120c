#include "sim/scene.h"

#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

#include "common/config.h"
#include "common/errors.h"
#include "common/format.h"
#include "model/parameters.h"

namespace roughvib::sim {

namespace {

using config::Binding;
using config::Doc;
using config::Field;
using config::Type;

// A rough profile (Section 4.4), generated or read.
const Binding<ProfileSpec>& ProfileBinding(const char* what) {
  auto make = [](const char* w) {
    return Binding<ProfileSpec>(
               "", std::string("Rough profile of the ") + w +
                       " (Section 4.4): generated from the scene seed, or read from a file.")
        .Add("generator", &ProfileSpec::generator, ProfileSourceNames(),
             Doc("uniform: independent heights uniform in +-height_range_m; slope-limited: a "
                 "bounded random walk "
                 "whose neighbour slope stays within +-max_slope_deg; file: read `file`."))
        .Add("points", &ProfileSpec::points, Doc("Number of profile points (generated).").Min(3))
        .Add("spacing_m", &ProfileSpec::spacing_m,
             Doc("Distance between neighbouring points (generated).").Unit("m").Above(0))
        .Add(
            "height_range_m", &ProfileSpec::height_range_m,
            Doc("Heights within [-height_range_m, height_range_m] (generated).").Unit("m").Above(0))
        .Add("max_slope_deg", &ProfileSpec::max_slope_deg,
             Doc("Largest neighbour slope (slope-limited).").Unit("deg").Above(0).Below(90))
        .Add("file", &ProfileSpec::file,
             Doc("Profilometer trace (generator file): CSV position_m,height_m or HDF5 "
                 "/position_m, /height_m "
                 "(data_schema/profile.md); relative to the scene file."));
  };
  static const auto slider = make("slider");
  static const auto counter = make("counter surface");
  return std::string(what) == "slider" ? slider : counter;
}

const Binding<Scene::Body>& BodyBinding() {
  static const auto b =
      Binding<Scene::Body>("", "The rigid body: a 1-dof point mass or a 2-dof slider (x, phi).")
          .Add("kind", &Scene::Body::kind, BodyKindNames(),
               Doc("point: 1-dof vertical x; slider: 2-dof (x, phi), Fig. 2.").Required())
          .Add("mass_kg", &Scene::Body::mass_kg, Doc("Mass m.").Unit("kg").Above(0).Required())
          .Add("width_m", &Scene::Body::width_m,
               Doc("Slider width w (slider only).").Unit("m").Above(0))
          .Add("kl", &Scene::Body::kl,
               Doc("Slider height over width k_l = l/w (slider only).").Min(0));
  return b;
}

const Binding<Scene::Contacts>& ContactsBinding() {
  static const auto b =
      Binding<Scene::Contacts>("", "Contact points of the body.")
          .Add("kind", &Scene::Contacts::kind, ContactsKindNames(),
               Doc("single: the body's point; pair: two points at +-r, l/2 below the CoM; profile: "
                   "a rough contact "
                   "shape of many points l/2 below the CoM (Sec. 4.4).")
                   .Required())
          .Add("kr", &Scene::Contacts::kr,
               Doc("Contact offset over width k_r = r/w (pair only).").Min(0).Max(0.5))
          .Add("profile", &Scene::Contacts::profile, ProfileBinding("slider"),
               Doc("The slider's rough contact shape (profile only)."));
  return b;
}

const Binding<Scene::Surface>& SurfaceBinding() {
  Field xi =
      config::PlainField("xi_deg", Type::kNumber,
                         "Sawtooth angle xi (rough/profile: the closed-form initial state only).");
  xi.unit = "deg";
  xi.minimum = 0.0, xi.exclusive_minimum = true;
  xi.maximum = 90.0, xi.exclusive_maximum = true;
  xi.required = true;
  static const auto b =
      Binding<Scene::Surface>("", "The counter surface, moving horizontally at speed_m_s.")
          .Add("kind", &Scene::Surface::kind, SurfaceKindNames(),
               Doc("ideal: Fig. 1c, every impact at the same height with the surface moving up at "
                   "v_v = v_s "
                   "tan(xi); sawtooth: ramps of angle xi and height tooth_height_m (Fig. 3).")
                   .Required())
          .Custom(
              xi,
              [](const nlohmann::json& v, Scene::Surface& out, const config::ReadContext&) {
                out.xi_rad = model::DegToRad(v.get<double>());
              },
              [](const Scene::Surface& in, nlohmann::json& j) {
                j["xi_deg"] = model::RadToDeg(in.xi_rad);
              })
          .Add("tooth_height_m", &Scene::Surface::tooth_height_m,
               Doc("Sawtooth height (sawtooth only).").Unit("m").Above(0))
          .Add("phase_m", &Scene::Surface::phase_m,
               Doc("Sawtooth offset along the surface at t = 0.").Unit("m"))
          .Add("profile", &Scene::Surface::profile, ProfileBinding("counter surface"),
               Doc("rough: the generated periodic counter surface; profile: its measured trace "
                   "(generator file), "
                   "closed periodically."));
  return b;
}

const Binding<Scene::Restitution>& RestitutionBinding() {
  static const auto b =
      Binding<Scene::Restitution>("", "Poisson coefficients of restitution (Section 4.1).")
          .Add("normal", &Scene::Restitution::normal,
               Doc("eps_N: expansion impulse = eps_N x compression impulse.")
                   .Min(0)
                   .Below(1)
                   .Required())
          .Add("tangential", &Scene::Restitution::tangential,
               Doc("eps_T: tangential Poisson coefficient.").Min(0).Max(1));
  return b;
}

const config::EnumNames<InitialKind>& InitialKindNames() {
  static const config::EnumNames<InitialKind> n{{InitialKind::kSteady, "steady"},
                                                {InitialKind::kExplicit, "explicit"}};
  return n;
}

const Binding<Scene::Initial>& InitialBinding() {
  static const auto b =
      Binding<Scene::Initial>(
          "",
          "Initial state: the closed-form steady state just after an impact (steady), or explicit.")
          .Add("kind", &Scene::Initial::kind, InitialKindNames(), Doc("steady | explicit"))
          .Add("x_m", &Scene::Initial::x_m, Doc("Initial x (explicit).").Unit("m"))
          .Add("phi_rad", &Scene::Initial::phi_rad, Doc("Initial phi (explicit).").Unit("rad"))
          .Add("xdot_m_s", &Scene::Initial::xdot_m_s, Doc("Initial xdot (explicit).").Unit("m/s"))
          .Add("phidot_rad_s", &Scene::Initial::phidot_rad_s,
               Doc("Initial phidot (explicit).").Unit("rad/s"));
  return b;
}

const Binding<Scene::Numerics>& NumericsBinding() {
  static const auto b =
      Binding<Scene::Numerics>("", "Accuracy knobs; `roughvib convergence` shows what each costs.")
          .Add("flight", &Scene::Numerics::flight, FlightMethodNames(),
               Doc("exact: closed-form ballistic flight; rk4: fourth-order Runge-Kutta steps."))
          .Add("events", &Scene::Numerics::events, EventMethodNames(),
               Doc("exact: contact time to machine precision; tolerance: steps halved until the "
                   "penetration is "
                   "within penetration_tolerance_m (the paper's method)."))
          .Add("rk4_step_s", &Scene::Numerics::rk4_step_s,
               Doc("RK4 (and tolerance-event) step.").Unit("s").Above(0))
          .Add("penetration_tolerance_m", &Scene::Numerics::penetration_tolerance_m,
               Doc("Allowed interpenetration for tolerance events.").Unit("m").Above(0))
          .Add("contact_tolerance_m", &Scene::Numerics::contact_tolerance_m,
               Doc("Gap below which a contact point counts as closed.").Unit("m").Above(0))
          .Add("max_impacts", &Scene::Numerics::max_impacts,
               Doc("Impact budget; reaching it ends the run with regime impact-budget.").Min(1));
  return b;
}

const Binding<Scene::Output>& OutputBinding() {
  static const auto b =
      Binding<Scene::Output>("", "What to write; unrequested outputs are never computed.")
          .Add("sample_rate_Hz", &Scene::Output::sample_rate_Hz,
               Doc("Time-series sample rate.").Unit("Hz").Above(0))
          .Add("channels", &Scene::Output::channels,
               Doc("Time-series channels: any of x, phi, xdot, phidot."))
          .Add("impacts", &Scene::Output::impacts,
               Doc("Write the impact log (time, contact, impulses, LCP size, pivots)."));
  return b;
}

const Binding<WearSpec>& WearBinding() {
  static const auto b =
      Binding<WearSpec>("",
                        "Run-in wear, Eq. (39), after each cycle of duration_s (Section 4.4.1).")
          .Add("cycles", &WearSpec::cycles,
               Doc("Wear cycles after the initial run (the paper: about 20).").Min(0))
          .Add("u_max_m", &WearSpec::u_max_m,
               Doc("Eq. (39)'s u_Max: recession of the most loaded point per cycle.")
                   .Unit("m")
                   .Above(0))
          .Add("steady_tolerance", &WearSpec::steady_tolerance,
               Doc("Steady shape when the rms of a cycle's recession minus its least-squares line, "
                   "over the worn "
                   "points, is below this fraction of u_max_m.")
                   .Above(0));
  return b;
}

}  // namespace

const config::EnumNames<BodyKind>& BodyKindNames() {
  static const config::EnumNames<BodyKind> n{{BodyKind::kPoint, "point"},
                                             {BodyKind::kSlider, "slider"}};
  return n;
}
const config::EnumNames<ContactsKind>& ContactsKindNames() {
  static const config::EnumNames<ContactsKind> n{{ContactsKind::kSingle, "single"},
                                                 {ContactsKind::kPair, "pair"},
                                                 {ContactsKind::kProfile, "profile"}};
  return n;
}
const config::EnumNames<SurfaceKind>& SurfaceKindNames() {
  static const config::EnumNames<SurfaceKind> n{{SurfaceKind::kIdeal, "ideal"},
                                                {SurfaceKind::kSawtooth, "sawtooth"},
                                                {SurfaceKind::kRough, "rough"},
                                                {SurfaceKind::kProfile, "profile"}};
  return n;
}
const config::EnumNames<FlightMethod>& FlightMethodNames() {
  static const config::EnumNames<FlightMethod> n{{FlightMethod::kExact, "exact"},
                                                 {FlightMethod::kRk4, "rk4"}};
  return n;
}
const config::EnumNames<EventMethod>& EventMethodNames() {
  static const config::EnumNames<EventMethod> n{{EventMethod::kExact, "exact"},
                                                {EventMethod::kTolerance, "tolerance"}};
  return n;
}
const config::EnumNames<ProfileSource>& ProfileSourceNames() {
  static const config::EnumNames<ProfileSource> n{{ProfileSource::kUniform, "uniform"},
                                                  {ProfileSource::kSlopeLimited, "slope-limited"},
                                                  {ProfileSource::kFile, "file"}};
  return n;
}

const Binding<Scene>& SceneBinding() {
  Field seed = config::PlainField(
      "seed", Type::kInteger, "Seed of the rough profiles (and of an ensemble's realisations).");
  seed.minimum = 0;
  seed.maximum = 9007199254740992.0;  // 2^53: exact in JSON numbers
  seed.required = false;
  static const auto b =
      Binding<Scene>("roughvib scene",
                     "One simulation of Section 4 of the paper: body, contacts, counter surface, "
                     "loads, impact laws, "
                     "numerics and outputs.")
          .Ignore(config::PlainField("$schema", Type::kString))
          .Ignore(config::PlainField("comment", Type::kString))
          .Add("body", &Scene::body, BodyBinding(), Doc("The rigid body.").Required())
          .Add("contacts", &Scene::contacts, ContactsBinding(),
               Doc("Its contact points.").Required())
          .Add("surface", &Scene::surface, SurfaceBinding(), Doc("The counter surface.").Required())
          .Add("load_N", &Scene::load_N,
               Doc("Constant load F on the centre of mass.").Unit("N").Above(0).Required())
          .Add("speed_m_s", &Scene::speed_m_s,
               Doc("Sliding speed v_s.").Unit("m/s").Above(0).Required())
          .Add("restitution", &Scene::restitution, RestitutionBinding(),
               Doc("Coefficients of restitution.").Required())
          .Add("friction", &Scene::friction,
               Doc("Coulomb friction coefficient mu (0 builds no tangential unknowns).").Min(0))
          .Add("duration_s", &Scene::duration_s,
               Doc("Simulated time T_sim.").Unit("s").Above(0).Required())
          .Add("initial", &Scene::initial, InitialBinding(), Doc("Initial state."))
          .Add("numerics", &Scene::numerics, NumericsBinding(), Doc("Accuracy knobs."))
          .Add("output", &Scene::output, OutputBinding(), Doc("Outputs."))
          .Custom(
              seed,
              [](const nlohmann::json& v, Scene& out, const config::ReadContext&) {
                out.seed = v.get<std::uint64_t>();
              },
              [](const Scene& in, nlohmann::json& j) { j["seed"] = in.seed; })
          .Add("wear", &Scene::wear, WearBinding(), Doc("Run-in wear (rough scenes)."));
  return b;
}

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
      throw ConfigError(src, "output.channels",
                        "unknown channel \"" + c + "\" (x, phi, xdot, phidot)");
  }
  const bool rough_surface =
      surface.kind == SurfaceKind::kRough || surface.kind == SurfaceKind::kProfile;
  if (contacts.kind == ContactsKind::kProfile) {
    if (body.kind != BodyKind::kSlider)
      throw ConfigError(src, "contacts.kind", "\"profile\" needs body.kind \"slider\"");
    if (!rough_surface)
      throw ConfigError(
          src, "surface.kind",
          "a profile contact shape runs on a \"rough\" or \"profile\" counter surface");
    if (numerics.flight != FlightMethod::kExact)
      throw ConfigError(src, "numerics.flight",
                        "rough scenes build only the exact ballistic flight (RK4 is exact for it)");
    if (contacts.profile.generator == ProfileSource::kFile && !contacts.profile.file)
      throw ConfigError(src, "contacts.profile.file", "generator \"file\" needs a file name");
  } else if (rough_surface) {
    throw ConfigError(src, "contacts.kind",
                      "a rough counter surface needs contacts.kind \"profile\" (Section 4.4)");
  }
  if (surface.kind == SurfaceKind::kProfile && surface.profile.generator != ProfileSource::kFile)
    throw ConfigError(src, "surface.profile.generator",
                      "surface.kind \"profile\" is a measured trace: use generator \"file\"");
  if (surface.kind == SurfaceKind::kRough && surface.profile.generator == ProfileSource::kFile)
    throw ConfigError(src, "surface.kind",
                      "a profile read from a file is surface.kind \"profile\"");
  if (surface.kind == SurfaceKind::kProfile && !surface.profile.file)
    throw ConfigError(src, "surface.profile.file", "surface.kind \"profile\" needs a file name");
  if (numerics.flight == FlightMethod::kRk4 && numerics.rk4_step_s > duration_s)
    throw ConfigError(src, "numerics.rk4_step_s", "step longer than duration_s");
  ValidateModelRange(src);
}

// The model's range (issue 34): settings the impact law or the contact search cannot represent,
// refused before the run rather than ending in a failed post-impact check.
void Scene::ValidateModelRange(const std::string& src) const {
  if (surface.kind != SurfaceKind::kSawtooth) return;
  // A point body (x only) on a ramp of angle xi: the facet's normal and tangent move x by cos xi
  // and sin xi, so Poisson-Coulomb's slide case has the normal impulse -gN / (cos xi (cos xi -
  // mu sin xi) / m): no consistent solution (a Painleve-like case: friction would pull the ball
  // into the ramp more than the normal impulse lifts it) once mu tan(xi) >= 1.
  if (body.kind == BodyKind::kPoint && friction > 0 && friction * std::tan(surface.xi_rad) >= 1)
    throw ConfigError(
        src, "friction",
        "friction = " + FormatNumber(friction) +
            " with a point body on a sawtooth "
            "of xi = " +
            FormatNumber(surface.xi_rad * 180 / std::numbers::pi) +
            " deg: mu tan(xi) = " + FormatNumber(friction * std::tan(surface.xi_rad)) +
            " >= 1, where a 1-dof ball's frictional impact on the ramp has no "
            "solution; use friction < cot(xi) = " +
            FormatNumber(1 / std::tan(surface.xi_rad)) +
            " (Section 4.2's ball is frictionless) or body.kind \"slider\"");
  // Teeth the contact search can resolve: a tooth 1000 x the contact tolerance high (the search
  // places contacts on a ramp to the tolerance; smaller teeth close contacts nanometres above
  // the surface, at rounding of the ramp's abscissa).
  if (surface.tooth_height_m < 1e3 * numerics.contact_tolerance_m)
    throw ConfigError(src, "surface.tooth_height_m",
                      "tooth_height_m = " + FormatNumber(surface.tooth_height_m) +
                          " m is below 1000 x numerics.contact_tolerance_m (" +
                          FormatNumber(numerics.contact_tolerance_m) +
                          " m), smaller than the contact search resolves: use taller teeth (the "
                          "paper's are 1-4 um), a smaller contact_tolerance_m, or surface.kind "
                          "\"ideal\"");
}

Scene SceneFromJson(nlohmann::json j, const std::string& source,
                    const std::vector<std::string>& overrides) {
  for (const auto& o : overrides) config::ApplyOverride(j, o, source + " (--set " + o + ")");
  Scene s = SceneBinding().Read(j, {source, ""});
  s.source = source;
  // Profile files are named relative to the scene file's folder.
  std::string dir;
  if (const auto slash = source.rfind('/'); slash != std::string::npos)
    dir = source.substr(0, slash + 1);
  for (ProfileSpec* p : {&s.contacts.profile, &s.surface.profile})
    if (p->file && !p->file->empty() && (*p->file)[0] != '/') p->file = dir + *p->file;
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

Scene ReadScene(const std::string& path, const std::vector<std::string>& overrides) {
  return SceneFromJson(config::ReadJsonFile(path), path, overrides);
}

nlohmann::json SceneToJson(const Scene& s) {
  nlohmann::json j = SceneBinding().Write(s);
  if (!s.rough()) {  // the rough-only blocks: a scene builds (and reports) only what it uses
    j["contacts"].erase("profile");
    j["surface"].erase("profile");
    j.erase("seed");
    j.erase("wear");
  }
  return j;
}

nlohmann::json SceneJsonSchema() { return config::SchemaDocument(SceneBinding().Spec(), "scene"); }

}  // namespace roughvib::sim
