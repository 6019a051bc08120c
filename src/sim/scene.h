// A scene: the body, its contact points, the counter surface, loads, impact laws, numerics and
// outputs of one simulation (paper Section 4). Read from JSON (data_schema/scene.schema.json),
// strictly: unknown keys and out-of-range values are errors naming the key path.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/binding.h"
#include "model/parameters.h"

namespace roughvib::sim {

enum class BodyKind { kPoint, kSlider };  // 1-dof x, or 2-dof (x, phi)
enum class ContactsKind {
  kSingle,
  kPair,
  kProfile
};  // one point; two at +-r, l/2 below the
    // CoM; a rough contact shape (Sec. 4.4)
enum class SurfaceKind {
  kIdeal,
  kSawtooth,
  kRough,
  kProfile
};  // Fig. 1c's imposed v_v; a
    // sawtooth (Fig. 3); a generated rough or a measured periodic profile
enum class FlightMethod { kExact, kRk4 };  // closed-form ballistic, or RK4 (the paper's)
enum class EventMethod {
  kExact,
  kTolerance
};                                              // root to machine precision, or the paper's
                                                // step halving to a penetration tolerance
enum class InitialKind { kSteady, kExplicit };  // closed-form steady state, or given

struct Profile;

// Where a rough profile comes from: generated (independent uniform heights, or a slope-limited
// walk; sim/profile.h) from the scene seed, or read from a profilometer trace.
enum class ProfileSource { kUniform, kSlopeLimited, kFile };

// A rough profile of Section 4.4: generated (seeded) or read from a file (io/profile.h). The
// defaults are the slider's (400 points at 25 um within +-1 um); the counter surface has its own
// (Scene::Surface::profile).
struct ProfileSpec {
  ProfileSource generator = ProfileSource::kUniform;
  int points = 400;  // generated profiles
  double spacing_m = 25e-6;
  double height_range_m = 1e-6;     // heights within [-height_range_m, height_range_m]
  double max_slope_deg = 1.56;      // slope-limited only
  std::optional<std::string> file;  // kFile: CSV position_m,height_m or HDF5 (relative paths:
                                    // to the scene file's folder once read)
};

// Section 4.4.1's run-in wear, Eq. (39), applied after each cycle of duration_s (used by
// `roughvib ensemble`; a single `simulate` run only books the per-point energy when cycles > 0).
struct WearSpec {
  int cycles = 0;                 // wear cycles after the initial run (0 = no wear block)
  double u_max_m = 2e-6;          // Eq. (39): the most loaded point recedes by u_max
  double steady_tolerance = 0.1;  // steady shape: see report/rough_ensemble.h
};

struct Scene {
  struct Body {
    BodyKind kind = BodyKind::kPoint;
    double mass_kg = 0;     // m > 0
    double width_m = 0.01;  // w > 0 (slider only; J = m (w^2 + l^2) / 12)
    double kl = 0.2;        // l / w >= 0 (slider only)
  } body;
  struct Contacts {
    ContactsKind kind = ContactsKind::kSingle;
    double kr = 0.25;     // r / w in [0, 0.5] (pair only)
    ProfileSpec profile;  // profile only: the slider's contact shape (heights below l/2)
  } contacts;
  struct Surface {
    SurfaceKind kind = SurfaceKind::kIdeal;
    double xi_rad = 0;             // sawtooth angle, 0 < xi < pi/2; ideal: v_v = v_s tan(xi)
    double tooth_height_m = 1e-6;  // sawtooth height H > 0 (period H / tan(xi))
    double phase_m = 0;            // sawtooth (rough) offset along the surface at t = 0 [m]
    // rough / profile only: the periodic counter surface, 10 000 points at 22 um within +-2 um.
    ProfileSpec profile{.points = 10000,
                        .spacing_m = 22e-6,
                        .height_range_m = 2e-6,
                        .max_slope_deg = 2.25,
                        .file = {}};
  } surface;
  std::uint64_t seed = 1;  // rough profiles: the slider uses DeriveSeed(seed, 0, 0), the counter
                           // surface DeriveSeed(seed, 0, 1) (sim/profile.h)
  WearSpec wear;
  // Profiles fixed in code (a worn slider, an ensemble's realisation); null = generate or read
  // from contacts.profile / surface.profile.
  std::shared_ptr<const Profile> slider_profile, counter_profile;
  double load_N = 0;     // F > 0, downward on the centre of mass
  double speed_m_s = 0;  // v_s > 0, the counter surface moves under the body
  struct Restitution {
    double normal = 0;      // eps_N in [0, 1)
    double tangential = 0;  // eps_T in [0, 1]
  } restitution;
  double friction = 0;    // Coulomb mu >= 0
  double duration_s = 0;  // T_sim > 0
  struct Initial {
    InitialKind kind = InitialKind::kSteady;
    double x_m = 0, phi_rad = 0, xdot_m_s = 0, phidot_rad_s = 0;  // explicit only
  } initial;
  struct Numerics {
    FlightMethod flight = FlightMethod::kExact;
    EventMethod events = EventMethod::kExact;
    double rk4_step_s = 1e-7;               // the paper's 0.1 us
    double penetration_tolerance_m = 1e-8;  // the paper's 0.01 um (kTolerance events)
    double contact_tolerance_m = 1e-12;     // gap below which a point counts as closed
    long max_impacts = 50'000'000;          // hard budget; reaching it is a reported regime
  } numerics;
  struct Output {
    double sample_rate_Hz = 2e6;  // time-series rate
    std::vector<std::string> channels = {"x", "phi", "xdot", "phidot"};
    bool impacts = true;  // write the impact log
  } output;

  std::string source;  // file the scene came from ("" if built in code)

  // Throws ConfigError naming the key path for any inconsistency the schema cannot express
  // (e.g. a point body with a pair of contacts).
  void Validate() const;
  // Part of Validate: the settings outside the model's range (a frictional point body on a
  // sawtooth with mu tan(xi) >= 1; teeth below 1000 contact tolerances).
  void ValidateModelRange(const std::string& src) const;
  int dof() const { return body.kind == BodyKind::kPoint ? 1 : 2; }
  bool rough() const { return contacts.kind == ContactsKind::kProfile; }
};

// The closed forms' parameter set of a scene (mass, load, speed, xi, eps, k_l, k_r, width; k_r = 0
// for a point body): the input of the steady initial state, Eqs. (4), (21)-(25), and of the
// closed-form references the studies compare with. The inverse is sim::SliderValues
// (scene_values.h).
model::SliderParameters ClosedFormParameters(const Scene& scene);

// The names of the scene's enums, as in the scene file (one table each: parsing, writing, schema).
const config::EnumNames<BodyKind>& BodyKindNames();            // point, slider
const config::EnumNames<ContactsKind>& ContactsKindNames();    // single, pair, profile
const config::EnumNames<SurfaceKind>& SurfaceKindNames();      // ideal, sawtooth, rough, profile
const config::EnumNames<FlightMethod>& FlightMethodNames();    // exact, rk4
const config::EnumNames<EventMethod>& EventMethodNames();      // exact, tolerance
const config::EnumNames<ProfileSource>& ProfileSourceNames();  // uniform, slope-limited, file

// The scene file's layout (data_schema/scene.schema.json): one description that parses, writes
// and documents a Scene.
const config::Binding<Scene>& SceneBinding();

// Parses and validates a scene. `overrides` are "--set key.path=value" assignments applied
// before validation. Profile files are resolved against the scene file's folder. Throws
// ConfigError / roughvib::Error naming `source` and the key path.
Scene SceneFromJson(nlohmann::json j, const std::string& source,
                    const std::vector<std::string>& overrides = {});
Scene ReadScene(const std::string& path, const std::vector<std::string>& overrides = {});
// Every key of the scene (the rough-only profile, seed and wear blocks for rough scenes only).
nlohmann::json SceneToJson(const Scene& s);
nlohmann::json SceneJsonSchema();

}  // namespace roughvib::sim
