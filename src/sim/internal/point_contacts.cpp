// Sections 2-4.3: a point mass with one contact, or a slider with two contact points at +-r,
// l/2 below the centre of mass (Fig. 2), on Fig. 1c's idealised surface or a sawtooth (Fig. 3).
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "common/errors.h"
#include "model/closed_form.h"
#include "sim/internal/contact_models.h"
#include "sim/internal/surface.h"

namespace roughvib::sim::internal {

namespace {

// Body-frame offset of a contact point from the centre of mass: a along the slider's width,
// b vertical (b = -l/2 for the slider's bottom corners). Eq. (13), physics notes.
struct ContactPoint {
  double a = 0, b = 0;
};

// The scene compiled into exactly what it needs ("leave out what a scene does not need").
class PointContacts final : public ContactModel {
 public:
  PointContacts(const Scene& s, const Flight& flight) : scene_(s), flight_(flight) {
    const auto& b = s.body;
    slider_ = b.kind == BodyKind::kSlider;
    if (slider_) {
      const double l = b.kl * b.width_m;
      const double r = s.contacts.kr * b.width_m;
      points_ = {{-r, -l / 2}, {r, -l / 2}};  // left, right (Fig. 2)
    } else {
      points_ = {{0, 0}};
    }
    sawtooth_ = s.surface.kind == SurfaceKind::kSawtooth;
    if (sawtooth_) saw_.emplace(s.surface.xi_rad, s.surface.tooth_height_m);
    v_v_ = model::VerticalVelocity(s.speed_m_s, s.surface.xi_rad);  // Eq. (1)
  }

  int dof() const override { return slider_ ? 2 : 1; }
  int points() const override { return static_cast<int>(points_.size()); }

  std::vector<std::string> Built() const override {
    const Scene& s = scene_;
    std::vector<std::string> built;
    built.push_back(slider_ ? "body:slider-2dof" : "body:point-1dof");
    built.push_back(sawtooth_ ? "surface:sawtooth" : "surface:ideal");
    built.push_back(s.numerics.flight == FlightMethod::kExact ? "flight:exact" : "flight:rk4");
    built.push_back(s.numerics.events == EventMethod::kExact ? "events:exact"
                                                             : "events:penetration-tolerance");
    AddImpactBuilt(s, points_.size() > 1, built);
    built.push_back(OutputsBuilt(s));
    return built;
  }

  State Initial() override;
  std::optional<Hit> NextContact(const State& s0, double t0, double horizon,
                                 const HeldContacts& held) override;
  double WorstGap(const State& s, double t, bool* approaching) const override;
  double TrueGap(const State& s, double t, int point) const override {
    return Gap(points_[static_cast<std::size_t>(point)], s, t);
  }
  std::vector<int> Closed(const State& pre, double t, const Hit& hit, double contact_tolerance_m,
                          double* deepest_m) const override;
  ContactSet Kinematics(const State& pre, const std::vector<int>& active, double t) const override;

  void Finish(SimulationResult& result) const override {
    auto& sum = result.summary;
    sum.cliff_crossings = cliff_crossings_;
    if (cliff_crossings_ > 0)
      sum.warnings.push_back(
          std::to_string(cliff_crossings_) +
          " contact-point passages backwards over a sawtooth cliff below its top "
          "(vertical faces are not modelled)");
  }

 private:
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

  const Scene& scene_;
  const Flight& flight_;
  bool slider_ = false, sawtooth_ = false;
  double v_v_ = 0, z0_ = 0;
  std::vector<ContactPoint> points_;
  std::optional<Sawtooth> saw_;
  long cliff_crossings_ = 0;
};

State PointContacts::Initial() {
  State s;
  if (scene_.initial.kind == InitialKind::kExplicit) {
    s = {scene_.initial.x_m, scene_.initial.phi_rad, scene_.initial.xdot_m_s,
         scene_.initial.phidot_rad_s};
    if (!slider_) s.phi = s.phid = 0;
  } else {
    const model::ClosedFormResult cf = model::SolveClosedForm(ClosedFormParameters(scene_));
    if (!slider_) {
      if (!cf.xdot_E_m_s)
        throw ConfigError(scene_.source, "initial.kind",
                          std::string("the closed form has no steady state (") +
                              model::RegimeName(cf.regime) + "): give an explicit initial state");
      s.xd = *cf.xdot_E_m_s;  // Eq. (4)
    } else if (!sawtooth_) {
      // On the exact orbit of the idealised model: Eq. (21) without the small-angle step.
      if (!cf.phi_E_rad || !cf.xdot_E_rocking_exact_m_s ||
          cf.regime != model::Regime::kSteadyBouncing)
        throw ConfigError(scene_.source, "initial.kind",
                          std::string("the closed form has no steady rocking orbit (") +
                              model::RegimeName(cf.regime) + "): give an explicit initial state");
      s.phi = *cf.phi_E_rad;
      s.xd = *cf.xdot_E_rocking_exact_m_s;
      s.phid = *cf.phidot_E_exact_rad_s;
    } else {
      s = SmallAngleSteadyState(scene_, cf);  // Section 4.3: Eqs. (22), (24), (25)
    }
  }
  // Place the surface: the ideal plane through the first contact point, or the body on the
  // sawtooth with its first (left) contact touching, just after an impact.
  const ContactPoint& c = points_.front();
  if (!sawtooth_) {
    if (scene_.initial.kind == InitialKind::kSteady) {
      s.x = slider_ ? -c.a * std::sin(s.phi) : 0.0;  // x(0) = r sin(phi_E), Sec. 4.3
    }
    z0_ = PZ(c, s);
    if (scene_.initial.kind == InitialKind::kExplicit)
      z0_ = slider_ ? -scene_.body.kl * scene_.body.width_m / 2 : 0.0;
  } else if (scene_.initial.kind == InitialKind::kSteady) {
    // The lowest height at which no contact point is below the sawtooth: at least one touches.
    s.x = -kInf;
    for (const auto& p : points_)
      s.x = std::max(s.x,
                     saw_->Height(U(p, s, 0.0)) - (p.a * std::sin(s.phi) + p.b * std::cos(s.phi)));
  }
  return s;
}

std::optional<Hit> PointContacts::NextContact(const State& s0, double t0, double horizon,
                                              const HeldContacts& held) {
  double best = horizon;
  std::optional<double> hit;
  int who = -1;
  for (int i = 0; i < static_cast<int>(points_.size()); ++i) {
    const double from = held.Holds(i) ? held.t_min_s : 0.0;
    if (from > best) continue;
    if (auto h = FirstContact(points_[static_cast<std::size_t>(i)], s0, t0, from, best)) {
      if (!hit || *h < *hit) {
        hit = *h;
        who = i;
      }
      best = *hit;
    }
  }
  if (!hit) return std::nullopt;
  return Hit{*hit, who, 0.0};
}

std::optional<double> PointContacts::FirstContact(const ContactPoint& c, const State& s0, double t0,
                                                  double tau_from, double tau_to) {
  const double vs = scene_.speed_m_s;
  const double s_slope = sawtooth_ ? saw_->slope() : 0.0;
  const double g = flight_.g();
  // |gap''| bound: x'' = -g; the rotation adds |phid|^2 (|a| + |b|) to P_Z'' and to P_Y''.
  const double rot = (std::fabs(c.a) + std::fabs(c.b)) * s0.phid * s0.phid;
  const double K = g + rot * (1 + std::fabs(s_slope));
  // Bound on |dP_Y/dt|: the surface coordinate moves at vs +- B.
  const double B = (std::fabs(c.a) + std::fabs(c.b)) * std::fabs(s0.phid);
  double tau = tau_from;
  State s = flight_(s0, tau);
  double tooth = sawtooth_ ? saw_->Tooth(U(c, s, t0 + tau)) : 0.0;
  const bool monotone = vs > B * 1.0001;
  int guard = 0;
  while (tau < tau_to) {
    if (++guard > 1'000'000) return tau;  // unreachable in practice; never a hang
    // Far above every tooth: advance against the teeth's envelope, the plane S = H/2, skipping
    // teeth wholesale. Tooth by tooth, a ball launched 2.9 m high at v_s = 1e4 m/s over 14 um
    // teeth would cross ~1e7 pieces in one flight and hit the guard above, which then reported
    // a false contact metres above the surface (issue 34). Same conservative step as below,
    // with the envelope's gap and its rate PZd (the envelope does not move); one tooth height
    // of margin before the per-tooth search takes over again. Only after 1,000 teeth of one
    // search: a bounce is chaotic, so even a rounding-level change of where the search restarts
    // moves a long run's statistics (skipping from the first tooth moved the shipped campaign's
    // simulator-corrected C' by 6e-5 relative, a tenth of its interval); ordinary flights keep
    // the per-tooth path exactly.
    if (sawtooth_ && guard > 1000) {
      const double env_gap = PZ(c, s) - 0.5 * saw_->height_m();
      if (env_gap > saw_->height_m()) {
        const double gd = PZd(c, s);
        const double gp = env_gap - saw_->height_m();
        const double step =
            K > 0 ? (gd + std::sqrt(gd * gd + 2 * K * gp)) / K : (gd < 0 ? gp / -gd : kInf);
        if (tau + step >= tau_to) return std::nullopt;
        tau += std::max(step, 4e-16 * std::max(tau, 1e-300));
        s = flight_(s0, tau);
        tooth = saw_->Tooth(U(c, s, t0 + tau));
        continue;
      }
    }
    // End of the smooth piece: the contact point leaves tooth `tooth`.
    double tau_piece = tau_to;
    if (sawtooth_) {
      const double lam = saw_->period_m();
      const double u = U(c, s, t0 + tau);
      const double u_hi = (tooth + 1) * lam, u_lo = tooth * lam;
      if (monotone) {  // u strictly increasing: bracket the crossing of u_hi, then Newton
        const double lo = tau + (u_hi - u) / (vs + B), hi = tau + (u_hi - u) / (vs - B);
        if (lo < tau_to) {
          auto f = [&](double tt) { return U(c, flight_(s0, tt), t0 + tt) - u_hi; };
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
              const State sx = flight_(s0, x);
              double nx = x - fx / (PYd(c, sx) + vs);
              if (!(nx > a && nx < b)) nx = 0.5 * (a + b);
              x = nx;
              fx = f(x);
              if (fx < 0)
                a = x;
              else
                b = x;
              if (std::fabs(fx) <= 1e-15 * std::fabs(u_hi)) break;
            }
            // The piece ends at the crossing, not at the bracket's loose end: Newton from below
            // leaves b where the bracket started, up to ~3 us past the cliff, and over that
            // interval the point would be tested against this tooth's ramp extended past the
            // cliff, one tooth height H above the true surface (issue 15's phantom impacts). From
            // x the crossing is one more Newton step away, to second order in fx.
            if (fx >= 0) {
              tau_piece = x;
            } else {
              const State sx = flight_(s0, x);
              tau_piece = std::clamp(x - fx / (PYd(c, sx) + vs), a, b);
            }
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
      s = flight_(s0, tau);
    }
    tau = tau_piece;
    if (tau >= tau_to) break;
    s = flight_(s0, tau);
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

double PointContacts::WorstGap(const State& s, double t, bool* approaching) const {
  double w = kInf;
  *approaching = false;
  for (const auto& c : points_) {
    const double gap = Gap(c, s, t);
    if (gap < w) {
      w = gap;
      const double slope = sawtooth_ ? saw_->slope() : 0.0;
      *approaching = PZd(c, s) - slope * (PYd(c, s) + scene_.speed_m_s) < 0;
    }
  }
  return w;
}

std::vector<int> PointContacts::Closed(const State& pre, double t, const Hit& /*hit*/,
                                       double contact_tolerance_m, double* deepest_m) const {
  // Closed contacts: within the contact tolerance (or penetrating, tolerance events).
  std::vector<int> active;
  double deepest = 0;
  for (int i = 0; i < static_cast<int>(points_.size()); ++i) {
    const double gap = Gap(points_[static_cast<std::size_t>(i)], pre, t);
    if (gap <= contact_tolerance_m) {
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
      const double gap = Gap(points_[static_cast<std::size_t>(i)], pre, t);
      if (gap < best_gap) {
        best_gap = gap;
        best_i = i;
      }
    }
    active.push_back(best_i);
  }
  *deepest_m = deepest;
  return active;
}

ContactSet PointContacts::Kinematics(const State& s, const std::vector<int>& active,
                                     double /*t*/) const {
  const int p = static_cast<int>(active.size());
  const int n = dof();
  ContactSet cs;
  cs.W_N.resize(n, p);
  cs.W_T.resize(n, p);
  cs.wN_hat.resize(p);
  cs.wT_hat.resize(p);
  for (int k = 0; k < p; ++k) {
    const ContactPoint& c = points_[static_cast<std::size_t>(active[static_cast<std::size_t>(k)])];
    // Contact normal n and tangent t in (Y, Z), and the surface's velocity at the contact.
    double nY, nZ, tY, tZ, vY, vZ;
    if (sawtooth_) {
      // The facet normal of the counter surface: this is how a ramp passes v_v to the body.
      const double sl = saw_->slope(), h = std::sqrt(1 + sl * sl);
      nY = -sl / h;
      nZ = 1 / h;
      tY = 1 / h;
      tZ = sl / h;
      vY = -scene_.speed_m_s;
      vZ = 0;
    } else if (slider_) {
      // Section 3's idealised contact: the slider face's normal, the surface moving up at v_v.
      nY = -std::sin(s.phi);
      nZ = std::cos(s.phi);
      tY = std::cos(s.phi);
      tZ = std::sin(s.phi);
      vY = 0;
      vZ = v_v_;
    } else {
      nY = 0;
      nZ = 1;
      tY = 1;
      tZ = 0;  // Fig. 1c
      vY = 0;
      vZ = v_v_;
    }
    // Jacobians of the contact point: dP_Y/dqdot = (0, -a sin - b cos), dP_Z/dqdot = (1, a cos - b
    // sin).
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

}  // namespace

std::unique_ptr<ContactModel> MakePointContacts(const Scene& scene, const Flight& flight) {
  return std::make_unique<PointContacts>(scene, flight);
}

}  // namespace roughvib::sim::internal
