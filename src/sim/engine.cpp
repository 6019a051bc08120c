#include "sim/engine.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>

#include "model/closed_form.h"
#include "common/errors.h"
#include "sim/internal/impact.h"
#include "sim/internal/rough_engine.h"
#include "sim/internal/surface.h"

namespace roughvib::sim {

const char* RegimeName(Regime r) {
  switch (r) {
    case Regime::kBouncing: return "bouncing";
    case Regime::kNoImpacts: return "no-impacts";
    case Regime::kPersistentContact: return "persistent-contact";
    case Regime::kZeno: return "zeno";
    case Regime::kUnstableRotation: return "unstable-rotation";
    case Regime::kImpactBudget: return "impact-budget";
    case Regime::kImpactCheckFailed: return "impact-check-failed";
  }
  return "?";
}

namespace {

using internal::Sawtooth;

constexpr double kInf = std::numeric_limits<double>::infinity();

struct State {
  double x = 0, phi = 0, xd = 0, phid = 0;
};

// Body-frame offset of a contact point from the centre of mass: a along the slider's width,
// b vertical (b = -l/2 for the slider's bottom corners). Paper Eq. (13), physics notes.
struct ContactPoint {
  double a = 0, b = 0;
};

// The scene compiled into exactly what it needs ("leave out what a scene does not need").
class Engine {
 public:
  Engine(const Scene& s, const SimulateOptions& o) : scene_(s), opt_(o) {
    const auto& b = s.body;
    slider_ = b.kind == BodyKind::kSlider;
    g_ = s.load_N / b.mass_kg;
    Minv_ = Eigen::VectorXd(slider_ ? 2 : 1);
    Minv_(0) = 1.0 / b.mass_kg;
    if (slider_) {
      const double l = b.kl * b.width_m;
      inertia_ = b.mass_kg * (b.width_m * b.width_m + l * l) / 12.0;  // J = m (w^2 + l^2) / 12
      Minv_(1) = 1.0 / inertia_;
      const double r = s.contacts.kr * b.width_m;
      points_ = {{-r, -l / 2}, {r, -l / 2}};  // left, right (Fig. 2)
    } else {
      points_ = {{0, 0}};
    }
    sawtooth_ = s.surface.kind == SurfaceKind::kSawtooth;
    if (sawtooth_) saw_.emplace(s.surface.xi_rad, s.surface.tooth_height_m);
    v_v_ = s.speed_m_s * std::tan(s.surface.xi_rad);
    law_.eps_N = s.restitution.normal;
    law_.eps_T = s.restitution.tangential;
    law_.mu = s.friction;
    friction_ = s.friction > 0;
    for (const auto& c : s.output.channels) want_[c] = true;
    // What was built.
    built_.push_back(slider_ ? "body:slider-2dof" : "body:point-1dof");
    built_.push_back(sawtooth_ ? "surface:sawtooth" : "surface:ideal");
    built_.push_back(s.numerics.flight == FlightMethod::kExact ? "flight:exact" : "flight:rk4");
    built_.push_back(s.numerics.events == EventMethod::kExact ? "events:exact"
                                                              : "events:penetration-tolerance");
    built_.push_back(friction_ ? "impact:poisson-coulomb" : "impact:poisson-frictionless");
    built_.push_back("impact:scalar-law");
    if (points_.size() > 1)
      built_.push_back(friction_ ? "impact:lcp-lemke-normal+friction" : "impact:lcp-lemke-normal");
    if (friction_) built_.push_back("tangential-unknowns");
    std::string outs = "outputs:";
    for (const auto& c : s.output.channels) outs += c + ",";
    if (s.output.impacts) outs += "impact-log,";
    outs.pop_back();
    built_.push_back(outs);
  }

  SimulationResult Run();

 private:
  // ---- free flight: M qddot = (-F, 0); x quadratic, phi linear ----
  State Flight(const State& s0, double tau) const {
    if (scene_.numerics.flight == FlightMethod::kRk4) return Rk4(s0, tau);
    State s = s0;
    s.x = s0.x + s0.xd * tau - 0.5 * g_ * tau * tau;
    s.xd = s0.xd - g_ * tau;
    s.phi = s0.phi + s0.phid * tau;
    return s;
  }
  // RK4 with steps of at most h from s0 (the paper's integrator). For this right-hand side RK4 is
  // exact up to rounding, so its cost shows up in run time, not in accuracy.
  // Steps are taken on the grid k h from the flight start; the last grid state is cached, so a
  // sequence of increasing queries costs one step each (the event search queries in order).
  State Rk4(const State& s0, double tau) const {
    const double h = scene_.numerics.rk4_step_s;
    const bool same_flight = rk4_.valid && rk4_.s0.x == s0.x && rk4_.s0.xd == s0.xd &&
                             rk4_.s0.phi == s0.phi && rk4_.s0.phid == s0.phid;
    const long k_target = static_cast<long>(std::floor(tau / h));
    if (!same_flight || rk4_.k > k_target) rk4_ = {true, s0, 0, s0};
    while (rk4_.k < k_target) {
      rk4_.s = Rk4Step(rk4_.s, h);
      ++rk4_.k;
    }
    const double rest = tau - static_cast<double>(rk4_.k) * h;
    return rest > 0 ? Rk4Step(rk4_.s, rest) : rk4_.s;
  }
  State Rk4Step(State s, double dt) const {
    {
      // y' = (xd, phid, -g, 0); stages written out.
      const double k1x = s.xd, k1xd = -g_;
      const double k2x = s.xd + 0.5 * dt * k1xd, k2xd = -g_;
      const double k3x = s.xd + 0.5 * dt * k2xd, k3xd = -g_;
      const double k4x = s.xd + dt * k3xd, k4xd = -g_;
      s.x += dt / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
      s.xd += dt / 6 * (k1xd + 2 * k2xd + 2 * k3xd + k4xd);
      s.phi += dt * s.phid;
    }
    return s;
  }
  struct Rk4Cache {
    bool valid = false;
    State s0;
    long k = 0;
    State s;
  };
  mutable Rk4Cache rk4_;

  // ---- contact geometry ----
  double PY(const ContactPoint& c, double phi) const {
    return c.a * std::cos(phi) - c.b * std::sin(phi);
  }
  double PZ(const ContactPoint& c, const State& s) const {
    return s.x + c.a * std::sin(s.phi) + c.b * std::cos(s.phi);
  }
  double PYd(const ContactPoint& c, const State& s) const {
    return (-c.a * std::sin(s.phi) - c.b * std::cos(s.phi)) * s.phid;
  }
  double PZd(const ContactPoint& c, const State& s) const {
    return s.xd + (c.a * std::cos(s.phi) - c.b * std::sin(s.phi)) * s.phid;
  }
  // Surface coordinate under contact c at absolute time t.
  double U(const ContactPoint& c, const State& s, double t) const {
    return PY(c, s.phi) + scene_.speed_m_s * t + scene_.surface.phase_m;
  }
  double SurfaceHeight(double u) const { return sawtooth_ ? saw_->Height(u) : z0_; }
  // Vertical gap of contact c on the surface's true (discontinuous) profile.
  double Gap(const ContactPoint& c, const State& s, double t) const {
    return PZ(c, s) - SurfaceHeight(U(c, s, t));
  }

  // Earliest tau in (tau_from, tau_to] at which contact c closes (gap reaches 0 from above while
  // approaching), flying from s0 at absolute time t0. Conservative advancement: on each smooth
  // piece |gap''| <= K, so gap(tau + d) >= gap + gap' d - K d^2 / 2 and no contact can occur
  // before that bound's first root; steps shrink like Newton's towards a transversal root.
  std::optional<double> FirstContact(const ContactPoint& c, const State& s0, double t0,
                                     double tau_from, double tau_to);
  // The paper's method: fixed steps, halved until the penetration is within the tolerance.
  std::optional<double> FirstContactTolerance(const State& s0, double t0, double tau_to,
                                              double* penetration);

  internal::ContactSet Kinematics(const State& s, const std::vector<int>& active) const;
  void Sample(const State& s0, double t0, double t1);
  std::string Dump(const std::string& what, const State& s, double t) const;

  const Scene& scene_;
  const SimulateOptions& opt_;
  bool slider_ = false, sawtooth_ = false, friction_ = false;
  double g_ = 0, inertia_ = 0, v_v_ = 0, z0_ = 0;
  Eigen::VectorXd Minv_;
  std::vector<ContactPoint> points_;
  std::optional<Sawtooth> saw_;
  internal::ImpactLaw law_;
  std::map<std::string, bool> want_;
  std::vector<std::string> built_;
  SimulationResult result_;
  double next_sample_t_ = 0;
  long next_sample_k_ = 0;
  long cliff_crossings_ = 0;
};

std::optional<double> Engine::FirstContact(const ContactPoint& c, const State& s0, double t0,
                                           double tau_from, double tau_to) {
  const double vs = scene_.speed_m_s;
  const double s_slope = sawtooth_ ? saw_->slope() : 0.0;
  // |gap''| bound: x'' = -g; the rotation adds |phid|^2 (|a| + |b|) to P_Z'' and to P_Y''.
  const double rot = (std::fabs(c.a) + std::fabs(c.b)) * s0.phid * s0.phid;
  const double K = g_ + rot * (1 + std::fabs(s_slope));
  // Bound on |dP_Y/dt|: the surface coordinate moves at vs +- B.
  const double B = (std::fabs(c.a) + std::fabs(c.b)) * std::fabs(s0.phid);
  double tau = tau_from;
  State s = Flight(s0, tau);
  double tooth = sawtooth_ ? saw_->Tooth(U(c, s, t0 + tau)) : 0.0;
  const bool monotone = vs > B * 1.0001;
  int guard = 0;
  while (tau < tau_to) {
    if (++guard > 1'000'000) return tau;  // unreachable in practice; never a hang
    // End of the smooth piece: the contact point leaves tooth `tooth`.
    double tau_piece = tau_to;
    if (sawtooth_) {
      const double lam = saw_->period_m();
      const double u = U(c, s, t0 + tau);
      const double u_hi = (tooth + 1) * lam, u_lo = tooth * lam;
      if (monotone) {  // u strictly increasing: bracket the crossing of u_hi, then Newton
        const double lo = tau + (u_hi - u) / (vs + B), hi = tau + (u_hi - u) / (vs - B);
        if (lo < tau_to) {
          auto f = [&](double tt) { return U(c, Flight(s0, tt), t0 + tt) - u_hi; };
          double a = lo, b = std::min(hi, tau_to);
          const double fa = f(a), fb = f(b);
          if (fa >= 0) {
            tau_piece = a;
          } else if (fb < 0) {
            tau_piece = b;  // the crossing lies beyond tau_to
          } else {
            // Safeguarded Newton on u(tau) = u_hi with u' = dP_Y/dt + v_s > 0: quadratic
            // convergence in 3-4 steps; the bracket [a, b] keeps it safe.
            double x = a, fx = fa;
            for (int it = 0; it < 30 && b - a > 4e-16 * b; ++it) {
              const State sx = Flight(s0, x);
              double nx = x - fx / (PYd(c, sx) + vs);
              if (!(nx > a && nx < b)) nx = 0.5 * (a + b);
              x = nx;
              fx = f(x);
              if (fx < 0) a = x; else b = x;
              if (std::fabs(fx) <= 1e-15 * std::fabs(u_hi)) break;
            }
            tau_piece = b;
          }
        }
      } else {  // u may move both ways: conservative step to the nearer boundary
        const double d = std::min(u_hi - u, u - u_lo);
        tau_piece = std::min(tau_to, tau + std::max(d, 0.0) / (vs + B) + 1e-18);
      }
    }
    // Conservative advancement on [tau, tau_piece] against the linear piece of tooth `tooth`.
    while (true) {
      const double zs = sawtooth_ ? saw_->HeightOnTooth(U(c, s, t0 + tau), tooth) : z0_;
      const double gap = PZ(c, s) - zs;
      const double gd = PZd(c, s) - s_slope * (PYd(c, s) + vs);
      if (gap <= 0 && gd < 0) return tau;  // closed and approaching
      double step;
      const double gp = std::max(gap, 0.0);
      if (K > 0) {
        step = (gd + std::sqrt(gd * gd + 2 * K * gp)) / K;
      } else {
        step = gd < 0 ? gp / -gd : kInf;
      }
      if (tau + step >= tau_piece) break;
      // Converged: the step no longer moves tau, or the gap is closed to rounding while
      // approaching.
      if (step <= 4e-16 * std::max(tau, 1e-300) || (gd < 0 && gp <= 1e-22)) return tau + step;
      tau += step;
      s = Flight(s0, tau);
    }
    tau = tau_piece;
    if (tau >= tau_to) break;
    s = Flight(s0, tau);
    if (sawtooth_) {
      const double u = U(c, s, t0 + tau);
      if (monotone) {
        tooth += 1;  // the piece ended on the crossing of the tooth's upper boundary
      } else {
        const double new_tooth = saw_->Tooth(u);
        // Backwards over a cliff: below its top this would be a vertical-face contact, which
        // the model does not include; count it.
        if (new_tooth < tooth && PZ(c, s) < saw_->HeightOnTooth(u, new_tooth)) ++cliff_crossings_;
        tooth = new_tooth;
      }
    }
  }
  return std::nullopt;
}

std::optional<double> Engine::FirstContactTolerance(const State& s0, double t0, double tau_to,
                                                    double* penetration) {
  const double h = scene_.numerics.rk4_step_s;
  const double delta = scene_.numerics.penetration_tolerance_m;
  auto worst = [&](double tau, bool* approaching) {
    const State s = Flight(s0, tau);
    double w = kInf;
    *approaching = false;
    for (const auto& c : points_) {
      const double gap = Gap(c, s, t0 + tau);
      if (gap < w) {
        w = gap;
        const double slope = sawtooth_ ? saw_->slope() : 0.0;
        *approaching = PZd(c, s) - slope * (PYd(c, s) + scene_.speed_m_s) < 0;
      }
    }
    return w;
  };
  double tau = 0;
  bool appr = false;
  while (tau < tau_to) {
    const double next = std::min(tau + h, tau_to);
    const double w = worst(next, &appr);
    if (w <= 0 && appr) {
      double lo = tau, hi = next, whi = w;
      while (whi < -delta) {  // halve the step until the interpenetration is within delta
        const double mid = 0.5 * (lo + hi);
        const double wm = worst(mid, &appr);
        if (wm > 0 || !appr) lo = mid;
        else { hi = mid; whi = wm; }
        if (hi - lo < 1e-18) break;
      }
      *penetration = -whi;
      return hi;
    }
    tau = next;
  }
  return std::nullopt;
}

internal::ContactSet Engine::Kinematics(const State& s, const std::vector<int>& active) const {
  const int p = static_cast<int>(active.size());
  const int dof = slider_ ? 2 : 1;
  internal::ContactSet cs;
  cs.W_N.resize(dof, p);
  cs.W_T.resize(dof, p);
  cs.wN_hat.resize(p);
  cs.wT_hat.resize(p);
  for (int k = 0; k < p; ++k) {
    const ContactPoint& c = points_[active[k]];
    // Contact normal n and tangent t in (Y, Z), and the surface's velocity at the contact.
    double nY, nZ, tY, tZ, vY, vZ;
    if (sawtooth_) {
      // The facet normal of the counter surface: this is how a ramp passes v_v to the body.
      const double sl = saw_->slope(), h = std::sqrt(1 + sl * sl);
      nY = -sl / h; nZ = 1 / h; tY = 1 / h; tZ = sl / h;
      vY = -scene_.speed_m_s; vZ = 0;
    } else if (slider_) {
      // Section 3's idealised contact: the slider face's normal, the surface moving up at v_v.
      nY = -std::sin(s.phi); nZ = std::cos(s.phi); tY = std::cos(s.phi); tZ = std::sin(s.phi);
      vY = 0; vZ = v_v_;
    } else {
      nY = 0; nZ = 1; tY = 1; tZ = 0;  // Fig. 1c
      vY = 0; vZ = v_v_;
    }
    // Jacobians of the contact point: dP_Y/dqdot = (0, -a sin - b cos), dP_Z/dqdot = (1, a cos - b sin).
    cs.W_N(0, k) = nZ;
    cs.W_T(0, k) = tZ;
    if (slider_) {
      const double jY = -c.a * std::sin(s.phi) - c.b * std::cos(s.phi);
      const double jZ = c.a * std::cos(s.phi) - c.b * std::sin(s.phi);
      cs.W_N(1, k) = nY * jY + nZ * jZ;
      cs.W_T(1, k) = tY * jY + tZ * jZ;
    }
    cs.wN_hat(k) = -(nY * vY + nZ * vZ);
    cs.wT_hat(k) = -(tY * vY + tZ * vZ);
  }
  return cs;
}

void Engine::Sample(const State& s0, double t0, double t1) {
  if (!opt_.keep_series || want_.empty()) return;
  const double dt = result_.series.dt_s;
  auto& ch = result_.series.channels;
  while (next_sample_t_ < t1 && next_sample_t_ <= scene_.duration_s) {
    const State s = Flight(s0, next_sample_t_ - t0);
    if (want_.count("x")) ch["x"].push_back(s.x);
    if (want_.count("phi")) ch["phi"].push_back(s.phi);
    if (want_.count("xdot")) ch["xdot"].push_back(s.xd);
    if (want_.count("phidot")) ch["phidot"].push_back(s.phid);
    ++next_sample_k_;
    next_sample_t_ = next_sample_k_ * dt;
  }
}

std::string Engine::Dump(const std::string& what, const State& s, double t) const {
  std::ostringstream m;
  m.precision(17);
  m << "post-impact check failed at t = " << t << " s: " << what << " state before the impact: x = "
    << s.x << " m, phi = " << s.phi << " rad, xdot = " << s.xd << " m/s, phidot = " << s.phid
    << " rad/s (replay with initial.kind = explicit)";
  return m.str();
}

SimulationResult Engine::Run() {
  using Clock = std::chrono::steady_clock;
  const auto wall0 = Clock::now();
  auto& sum = result_.summary;
  sum.built = built_;
  const double T = scene_.duration_s;
  result_.series.dt_s = 1.0 / scene_.output.sample_rate_Hz;

  // Initial state.
  State s;
  if (scene_.initial.kind == InitialKind::kExplicit) {
    s = {scene_.initial.x_m, scene_.initial.phi_rad, scene_.initial.xdot_m_s,
         scene_.initial.phidot_rad_s};
    if (!slider_) s.phi = s.phid = 0;
  } else {
    model::SliderParameters p;
    p.mass_kg = scene_.body.mass_kg;
    p.load_N = scene_.load_N;
    p.speed_m_s = scene_.speed_m_s;
    p.xi_rad = scene_.surface.xi_rad;
    p.eps = scene_.restitution.normal;
    p.kl = scene_.body.kl;
    p.kr = slider_ ? scene_.contacts.kr : 0.0;
    p.width_m = scene_.body.width_m;
    const model::ClosedFormResult cf = model::SolveClosedForm(p);
    if (!slider_) {
      if (!cf.xdot_E_m_s)
        throw ConfigError(scene_.source, "initial.kind",
                          std::string("the closed form has no steady state (") +
                              model::RegimeName(cf.regime) + "): give an explicit initial state");
      s.xd = *cf.xdot_E_m_s;  // Eq. (4)
    } else if (!sawtooth_) {
      // On the exact orbit of the idealised model: Eq. (21) without the small-angle step.
      if (!cf.phi_E_rad || !cf.xdot_E_rocking_exact_m_s || cf.regime != model::Regime::kSteadyBouncing)
        throw ConfigError(scene_.source, "initial.kind",
                          std::string("the closed form has no steady rocking orbit (") +
                              model::RegimeName(cf.regime) + "): give an explicit initial state");
      s.phi = *cf.phi_E_rad;
      s.xd = *cf.xdot_E_rocking_exact_m_s;
      s.phid = *cf.phidot_E_exact_rad_s;
    } else {
      // Section 4.3: the small-angle closed forms, Eqs. (22), (24), (25).
      if (!cf.phi_E_small_angle_rad || !cf.xdot_E_rocking_m_s)
        throw ConfigError(scene_.source, "initial.kind",
                          std::string("the closed form has no steady rocking orbit (") +
                              model::RegimeName(cf.regime) + "): give an explicit initial state");
      s.phi = *cf.phi_E_small_angle_rad;
      s.xd = *cf.xdot_E_rocking_m_s;
      s.phid = *cf.phidot_E_rad_s;
    }
  }
  // Place the surface: the ideal plane through the first contact point, or the body on the
  // sawtooth with its first (left) contact touching, just after an impact.
  {
    const ContactPoint& c = points_.front();
    if (!sawtooth_) {
      if (scene_.initial.kind == InitialKind::kSteady) {
        s.x = slider_ ? -c.a * std::sin(s.phi) : 0.0;  // x(0) = r sin(phi_E), Sec. 4.3
      }
      z0_ = PZ(c, s);
      if (scene_.initial.kind == InitialKind::kExplicit) z0_ = slider_ ? -scene_.body.kl * scene_.body.width_m / 2 : 0.0;
    } else if (scene_.initial.kind == InitialKind::kSteady) {
      // The lowest height at which no contact point is below the sawtooth: at least one touches.
      s.x = -kInf;
      for (const auto& p : points_)
        s.x = std::max(s.x, saw_->Height(U(p, s, 0.0)) - (p.a * std::sin(s.phi) + p.b * std::cos(s.phi)));
    }
  }

  const double half = 0.5 * T;
  std::vector<double> impact_times;
  std::vector<double> xdot_after;
  double t = 0;
  double last_flight = kInf;
  int short_flights = 0;
  int shrinking = 0;
  double shrink_start_t = 0;
  const bool tolerance_events = scene_.numerics.events == EventMethod::kTolerance;
  const bool show_progress = opt_.progress;
  int last_pct = -1;

  while (t < T) {
    // Next contact over the remaining time.
    double best = T - t;
    std::optional<double> hit;
    double pen = 0;
    if (tolerance_events) {
      hit = FirstContactTolerance(s, t, best, &pen);
    } else {
      for (const auto& c : points_) {
        if (auto h = FirstContact(c, s, t, 0.0, best)) {
          if (!hit || *h < *hit) hit = *h;
          best = *hit;
        }
      }
    }
    const double tau = hit ? *hit : T - t;
    Sample(s, t, t + tau);
    State pre = Flight(s, tau);
    const double t_hit = t + tau;
    if (!hit) {
      t = T;
      s = pre;
      break;
    }
    if (slider_ && std::fabs(pre.phi) > std::numbers::pi / 4) {
      sum.regime = Regime::kUnstableRotation;
      sum.regime_time_s = t_hit;
      sum.message = "the slider tipped over (|phi| > pi/4)";
      t = t_hit;
      s = pre;
      break;
    }
    // Closed contacts: within the contact tolerance (or penetrating, tolerance events).
    std::vector<int> active;
    double deepest = 0;
    for (int i = 0; i < static_cast<int>(points_.size()); ++i) {
      const double gap = Gap(points_[i], pre, t_hit);
      if (gap <= scene_.numerics.contact_tolerance_m) {
        active.push_back(i);
        deepest = std::max(deepest, -gap);
      }
    }
    if (active.empty()) {
      // The event search stops at a closing gap on a piece's linear extension; on the true
      // profile the nearest point is within rounding. Take the closest contact.
      int best_i = 0;
      double best_gap = kInf;
      for (int i = 0; i < static_cast<int>(points_.size()); ++i) {
        const double gap = Gap(points_[i], pre, t_hit);
        if (gap < best_gap) { best_gap = gap; best_i = i; }
      }
      active.push_back(best_i);
    }
    deepest = std::max(deepest, pen);
    sum.max_penetration_m = std::max(sum.max_penetration_m, deepest);
    const internal::ContactSet cs = Kinematics(pre, active);
    Eigen::VectorXd qd(slider_ ? 2 : 1);
    qd(0) = pre.xd;
    if (slider_) qd(1) = pre.phid;
    const internal::ImpactOutcome out = internal::ResolveImpact(qd, Minv_, cs, law_);
    if (!out.failure.empty()) {
      sum.regime = Regime::kImpactCheckFailed;
      sum.regime_time_s = t_hit;
      sum.message = Dump(out.failure, pre, t_hit);
      t = t_hit;
      s = pre;
      break;
    }
    ++sum.impacts;
    if (out.lcp_size > 0) {
      sum.lcp_sizes[out.lcp_size] += 2;  // compression and expansion
      sum.lcp_pivots += out.pivots;
      sum.max_lcp_residual = std::max(sum.max_lcp_residual, out.residual);
    }
    sum.sticks += out.sticks;
    s = pre;
    s.xd = out.qdot_E(0);
    if (slider_) s.phid = out.qdot_E(1);
    if (scene_.output.impacts)
      result_.impacts.push_back(internal::MakeImpactRecord(t_hit, active, out, deepest, s.xd, s.phid));
    if (t_hit >= half) {
      impact_times.push_back(t_hit);
      xdot_after.push_back(s.xd);
    }
    // Regimes that stop the run. A flight much shorter than the ones before it, repeatedly,
    // is persistent contact when the contacts leave with (almost) no separation velocity, and
    // Zeno accumulation when the flights shrink geometrically.
    const double flight = tau;
    const double sep = out.gN_E.minCoeff();
    const double vref = std::fabs(v_v_) + std::fabs(qd(0)) + 1e-300;
    if (sum.impacts > 1 && flight < 1e-9 * std::max(t_hit, 1e-300)) ++short_flights;
    else short_flights = 0;
    if (flight < 0.999 * last_flight) {
      if (shrinking++ == 0) shrink_start_t = t;  // t: the previous impact
    } else {
      shrinking = 0;
    }
    last_flight = flight;
    const bool stuck = short_flights >= 3 || (sep < 1e-12 * vref && sum.impacts > 1 && flight < 1e-6 * t_hit);
    if (stuck || (shrinking >= 60 && flight < 1e-6 * t_hit)) {
      // Flights that shrank impact after impact are Zeno accumulation (a ball settling on a
      // ramp: in the ramp's frame a bouncing ball with restitution eps); otherwise the contact
      // simply stayed closed.
      const bool zeno = shrinking >= 10;
      sum.regime = zeno ? Regime::kZeno : Regime::kPersistentContact;
      sum.regime_time_s = zeno ? shrink_start_t : t_hit;
      std::ostringstream msg;
      msg.precision(6);
      if (zeno) {
        msg << "impacts accumulate from t = " << shrink_start_t << " s: " << shrinking
            << " flights in a row shrinking towards zero, then the contact persists (t = " << t_hit
            << " s)";
      } else {
        msg << "a contact stays closed from t = " << t_hit
            << " s: it leaves each impact with no separation velocity";
      }
      sum.message = msg.str();
      t = t_hit;
      break;
    }
    if (sum.impacts >= scene_.numerics.max_impacts) {
      sum.regime = Regime::kImpactBudget;
      sum.regime_time_s = t_hit;
      sum.message = "numerics.max_impacts reached at t = " + std::to_string(t_hit) + " s";
      t = t_hit;
      break;
    }
    t = t_hit;
    if (show_progress) {
      const int pct = static_cast<int>(100 * t / T);
      if (pct != last_pct) {
        std::fprintf(stderr, "\rsimulate: %3d%%  %ld impacts", pct, sum.impacts);
        last_pct = pct;
      }
    }
  }
  if (show_progress) std::fprintf(stderr, "\rsimulate: 100%%  %ld impacts\n", sum.impacts);
  // A final sample exactly at T if the grid lands on it.
  Sample(s, t, t + 1e-300);
  sum.simulated_s = t;
  if (sum.regime == Regime::kBouncing) {
    sum.regime_time_s = T;
    if (sum.impacts == 0) {
      sum.regime = Regime::kNoImpacts;
      sum.message = "no impact within duration_s (the flight is longer)";
    } else {
      sum.message = "ran to duration_s";
    }
  }
  if (impact_times.size() >= 2) {
    const double n = static_cast<double>(impact_times.size() - 1);
    sum.impact_period_s = (impact_times.back() - impact_times.front()) / n;
    double lo = kInf, hi = 0;
    for (size_t i = 1; i < impact_times.size(); ++i) {
      const double d = impact_times[i] - impact_times[i - 1];
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    sum.periodic = (hi - lo) <= 1e-6 * *sum.impact_period_s;
  }
  if (!xdot_after.empty()) {
    double acc = 0;
    for (double v : xdot_after) acc += v;
    sum.xdot_E_m_s = acc / static_cast<double>(xdot_after.size());
  }
  sum.cliff_crossings = cliff_crossings_;
  if (cliff_crossings_ > 0)
    sum.warnings.push_back(std::to_string(cliff_crossings_) +
                           " contact-point passages backwards over a sawtooth cliff below its top "
                           "(vertical faces are not modelled)");
  if (tolerance_events && sum.max_penetration_m > scene_.numerics.penetration_tolerance_m * (1 + 1e-9))
    sum.warnings.push_back("penetration exceeded the tolerance (step halving stopped at 1e-18 s)");
  sum.wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  return std::move(result_);
}

}  // namespace

SimulationResult Simulate(const Scene& scene, const SimulateOptions& options) {
  scene.Validate();
  if (scene.rough()) return internal::SimulateRough(scene, options);  // Section 4.4
  Engine e(scene, options);
  return e.Run();
}

nlohmann::json ToJson(const SimulationSummary& s) {
  auto opt = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  nlohmann::json sizes = nlohmann::json::object();
  for (const auto& [k, v] : s.lcp_sizes) sizes[std::to_string(k)] = v;
  nlohmann::json j = {{"regime", RegimeName(s.regime)},
          {"regime_time_s", s.regime_time_s},
          {"message", s.message},
          {"impacts", s.impacts},
          {"max_penetration_m", s.max_penetration_m},
          {"wall_s", s.wall_s},
          {"simulated_s", s.simulated_s},
          {"impact_period_s", opt(s.impact_period_s)},
          {"xdot_E_m_s", opt(s.xdot_E_m_s)},
          {"periodic", s.periodic},
          {"built", s.built},
          {"lcp_sizes", sizes},
          {"lcp_pivots", s.lcp_pivots},
          {"max_lcp_residual", s.max_lcp_residual},
          {"sticks", s.sticks},
          {"cliff_crossings", s.cliff_crossings},
          {"warnings", s.warnings}};
  if (!s.profiles.is_null()) {
    j["profiles"] = s.profiles;
    j["max_concurrent_contacts"] = s.max_concurrent_contacts;
  }
  return j;
}

}  // namespace roughvib::sim
