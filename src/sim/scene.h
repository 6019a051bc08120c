// A scene: the body, its contact points, the counter surface, loads, impact laws, numerics and
// outputs of one simulation (paper Section 4). Read from JSON (data_schema/scene.schema.json),
// strictly: unknown keys and out-of-range values are errors naming the key path.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace roughvib::sim {

enum class BodyKind { kPoint, kSlider };           // 1-dof x, or 2-dof (x, phi)
enum class ContactsKind { kSingle, kPair };        // one point; two at +-r, l/2 below the CoM
enum class SurfaceKind { kIdeal, kSawtooth };      // Fig. 1c's imposed v_v; a sawtooth (Fig. 3)
enum class FlightMethod { kExact, kRk4 };          // closed-form ballistic, or RK4 (the paper's)
enum class EventMethod { kExact, kTolerance };     // root to machine precision, or the paper's
                                                   // step halving to a penetration tolerance
enum class InitialKind { kSteady, kExplicit };     // closed-form steady state, or given

struct Scene {
  struct Body {
    BodyKind kind = BodyKind::kPoint;
    double mass_kg = 0;   // m > 0
    double width_m = 0;   // w > 0 (slider only; J = m (w^2 + l^2) / 12)
    double kl = 0;        // l / w >= 0 (slider only)
  } body;
  struct Contacts {
    ContactsKind kind = ContactsKind::kSingle;
    double kr = 0;        // r / w in [0, 0.5] (pair only)
  } contacts;
  struct Surface {
    SurfaceKind kind = SurfaceKind::kIdeal;
    double xi_rad = 0;            // sawtooth angle, 0 < xi < pi/2; ideal: v_v = v_s tan(xi)
    double tooth_height_m = 0;    // sawtooth height H > 0 (period H / tan(xi))
    double phase_m = 0;           // sawtooth offset along the surface at t = 0 [m]
  } surface;
  double load_N = 0;        // F > 0, downward on the centre of mass
  double speed_m_s = 0;     // v_s > 0, the counter surface moves under the body
  struct Restitution {
    double normal = 0;      // eps_N in [0, 1)
    double tangential = 0;  // eps_T in [0, 1]
  } restitution;
  double friction = 0;      // Coulomb mu >= 0
  double duration_s = 0;    // T_sim > 0
  struct Initial {
    InitialKind kind = InitialKind::kSteady;
    double x_m = 0, phi_rad = 0, xdot_m_s = 0, phidot_rad_s = 0;  // explicit only
  } initial;
  struct Numerics {
    FlightMethod flight = FlightMethod::kExact;
    EventMethod events = EventMethod::kExact;
    double rk4_step_s = 1e-7;                 // the paper's 0.1 us
    double penetration_tolerance_m = 1e-8;    // the paper's 0.01 um (kTolerance events)
    double contact_tolerance_m = 1e-12;       // gap below which a point counts as closed
    long max_impacts = 50'000'000;            // hard budget; reaching it is a reported regime
  } numerics;
  struct Output {
    double sample_rate_Hz = 2e6;                                 // time-series rate
    std::vector<std::string> channels = {"x", "phi", "xdot", "phidot"};
    bool impacts = true;                                         // write the impact log
  } output;

  std::string source;  // file the scene came from ("" if built in code)

  // Throws ConfigError naming the key path for any inconsistency the schema cannot express
  // (e.g. a point body with a pair of contacts).
  void Validate() const;
  int dof() const { return body.kind == BodyKind::kPoint ? 1 : 2; }
};

// Parses and validates a scene. `overrides` are "--set key.path=value" assignments applied
// before validation. Throws ConfigError / roughvib::Error naming `source` and the key path.
Scene SceneFromJson(nlohmann::json j, const std::string& source,
                    const std::vector<std::string>& overrides = {});
Scene ReadScene(const std::string& path, const std::vector<std::string>& overrides = {});
nlohmann::json SceneToJson(const Scene& s);
nlohmann::json SceneJsonSchema();

}  // namespace roughvib::sim
