// Section 4.4: N slider points (body-frame offsets a_i along the width, b_i = -l/2 + h_i
// vertically) against a periodic piecewise-linear counter surface S(u) moving at v_s. The next
// contact is found without an all-pairs search per step:
//  1. coarse: the lowest slider point against the highest surface point, with a conservative
//     quadratic bound, jumps over the top of each flight;
//  2. fine: steps of at most a few surface segments and a vertical budget; per point a lower
//     bound on its height over the step against the range maximum of the surface the point can
//     pass (sparse table, O(1)) selects the few candidates;
//  3. exact: conservative advancement per candidate on each linear surface segment (Newton for
//     the segment boundary crossing), as for two contacts, to machine precision.
// Every point closed within numerics.contact_tolerance_m enters one impact.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "model/closed_form.h"
#include "sim/internal/contact_models.h"
#include "sim/internal/wear_energy.h"

namespace roughvib::sim::internal {

namespace {

class ProfileContacts final : public ContactModel {
 public:
  ProfileContacts(const Scene& s, const Flight& flight, RoughProfiles pr, bool point_energy)
      : scene_(s), flight_(flight), prof_(std::move(pr)) {
    const auto& b = s.body;
    const double l = b.kl * b.width_m;
    const auto& sh = prof_.slider->height_m;
    n_ = static_cast<int>(sh.size());
    const double ds = prof_.slider->spacing_m;
    for (int i = 0; i < n_; ++i) {
      a_.push_back((i - 0.5 * (n_ - 1)) * ds);  // centred on the CoM along the width
      b_.push_back(-l / 2 + sh[static_cast<size_t>(i)]);
      amax_ = std::max(amax_, std::fabs(a_.back()));
      bmax_ = std::max(bmax_, std::fabs(b_.back()));
    }
    S_ = prof_.counter->height_m;
    M_ = static_cast<long>(S_.size());
    dc_ = prof_.counter->spacing_m;
    slope_.resize(S_.size());
    for (long j = 0; j < M_; ++j)
      slope_[static_cast<size_t>(j)] =
          (S_[static_cast<size_t>((j + 1) % M_)] - S_[static_cast<size_t>(j)]) / dc_;
    smax_ = *std::max_element(S_.begin(), S_.end());
    // Sparse table of range maxima over the doubled (periodic) vertex array, ranges < 2^kLevels.
    std::vector<double> lvl(2 * S_.size());
    for (size_t k = 0; k < lvl.size(); ++k) lvl[k] = S_[k % S_.size()];
    st_.push_back(lvl);
    for (int k = 1; k < kLevels && (size_t{1} << k) <= lvl.size(); ++k) {
      const auto& prev = st_.back();
      const size_t half = size_t{1} << (k - 1);
      std::vector<double> cur(prev.size() - half);
      for (size_t q = 0; q < cur.size(); ++q) cur[q] = std::max(prev[q], prev[q + half]);
      st_.push_back(std::move(cur));
    }
    energy_ = point_energy || s.wear.cycles > 0;
    phase_ = s.surface.phase_m;
  }

  int dof() const override { return 2; }
  int points() const override { return n_; }

  std::vector<std::string> Built() const override {
    const Scene& s = scene_;
    std::vector<std::string> built = {
        "body:slider-2dof", "contacts:profile-" + std::to_string(n_),
        "surface:" + std::string(s.surface.kind == SurfaceKind::kRough ? "rough-" : "profile-") +
            std::to_string(M_) + "-periodic",
        "flight:exact",
        s.numerics.events == EventMethod::kExact ? "events:exact-envelope-pruned"
                                                 : "events:penetration-tolerance-fixed-step"};
    AddImpactBuilt(s, true, built);
    if (energy_) built.push_back("energy:per-point");
    built.push_back(OutputsBuilt(s));
    return built;
  }

  // The event search: candidates pruned by the envelope bound, then exact per point (above).
  std::optional<Hit> NextContact(const State& s0, double t0, double horizon,
                                 const HeldContacts& held) override;
  double WorstGap(const State& s, double t, bool* approaching) const override;
  double TrueGap(const State& s, double t, int point) const override {
    const double sp = std::sin(s.phi), cp = std::cos(s.phi);
    return PZ(point, s, sp, cp) - SurfaceHeight(U(point, sp, cp, t));
  }
  // The impact: every point within the contact tolerance, on its segment's facet.
  std::vector<int> Closed(const State& pre, double t, const Hit& hit, double contact_tolerance_m,
                          double* deepest_m) const override;
  ContactSet Kinematics(const State& pre, const std::vector<int>& active, double t) const override;
  State Initial() override;

  void Impacted(const Eigen::VectorXd& qd, const Eigen::VectorXd& Minv, const ContactSet& cs,
                const ImpactOutcome& out, const std::vector<int>& active,
                SimulationResult& result) override {
    if (!energy_) return;
    if (result.point_energy_J.empty()) result.point_energy_J.assign(static_cast<size_t>(n_), 0.0);
    AddPointEnergies(qd, Minv, cs, out, active, result.point_energy_J);
  }

  void Finish(SimulationResult& result) const override {
    auto& sum = result.summary;
    sum.profiles = {{"slider", ToJson(ComputeProfileStats(*prof_.slider, false))},
                    {"counter", ToJson(ComputeProfileStats(*prof_.counter, true))}};
    sum.profiles["slider"]["origin"] = prof_.slider->origin;
    sum.profiles["counter"]["origin"] = prof_.counter->origin;
    sum.profiles["seed"] = scene_.seed;
    sum.profiles["candidate_searches"] = candidate_searches_;
    sum.profiles["sustained_contact_phases"] = sum.sustained_contact_phases;
    sum.profiles["sustained_contact_impacts"] = sum.sustained_contact_impacts;
    sum.profiles["frictionless_fallbacks"] = sum.frictionless_fallbacks;
    sum.profiles["projected_m"] = sum.projected_m;
    if (energy_ && result.point_energy_J.empty())
      result.point_energy_J.assign(static_cast<size_t>(n_), 0.0);
  }

 private:
  static constexpr int kLevels = 13;  // ranges up to 4096 vertices; longer: the global maximum

  long Seg(double u) const { return static_cast<long>(std::floor(u / dc_)); }
  size_t Mod(long j) const {
    const long r = j % M_;
    return static_cast<size_t>(r < 0 ? r + M_ : r);
  }
  // Height of the linear piece of segment j (unwrapped index) at u.
  double SegHeight(long j, double u) const {
    const size_t jm = Mod(j);
    return S_[jm] + slope_[jm] * (u - static_cast<double>(j) * dc_);
  }
  double SurfaceHeight(double u) const { return SegHeight(Seg(u), u); }
  // Maximum vertex height over unwrapped vertex indices [j0, j1].
  double RangeMax(long j0, long j1) const {
    const long len = j1 - j0 + 1;
    if (len >= M_ || len >= (1L << st_.size())) return smax_;
    const size_t a = Mod(j0);
    const int k = 63 - __builtin_clzl(static_cast<unsigned long>(len));
    const size_t bidx = a + static_cast<size_t>(len) - (size_t{1} << k);
    return std::max(st_[static_cast<size_t>(k)][a], st_[static_cast<size_t>(k)][bidx]);
  }

  // Point geometry given sin/cos of phi.
  double PZ(int i, const State& s, double sp, double cp) const {
    return s.x + a_[i] * sp + b_[i] * cp;
  }
  double PZd(int i, const State& s, double sp, double cp) const {
    return s.xd + (a_[i] * cp - b_[i] * sp) * s.phid;
  }
  double PY(int i, double sp, double cp) const { return a_[i] * cp - b_[i] * sp; }
  double PYd(int i, const State& s, double sp, double cp) const {
    return (-a_[i] * sp - b_[i] * cp) * s.phid;
  }
  double U(int i, double sp, double cp, double t) const {
    return PY(i, sp, cp) + scene_.speed_m_s * t + phase_;
  }

  // Earliest tau in [ta, tb] at which point i closes (gap <= 0 while approaching), flying from
  // s0 at absolute time t0. Conservative advancement on the linear piece of each segment the
  // point passes: |gap''| <= Kz + |k_j| Ku, so gap(tau + d) >= gap + gap' d - K d^2 / 2 and no
  // contact can happen before that bound's first root.
  std::optional<double> PointContact(int i, const State& s0, double t0, double ta, double tb);

  const Scene& scene_;
  const Flight& flight_;
  RoughProfiles prof_;
  double amax_ = 0, bmax_ = 0, dc_ = 0, smax_ = 0, phase_ = 0;
  // Per-flight bounds: |Z''| <= Kz, |u''| <= Ku, |dY/dt| <= B.
  double Kz_ = 0, Ku_ = 0, B_ = 0;
  bool monotone_ = true;
  int n_ = 0;
  long M_ = 0;
  std::vector<double> a_, b_, S_, slope_;
  std::vector<std::vector<double>> st_;
  bool energy_ = false;
  long candidate_searches_ = 0;
};

// Section 4.3's small-angle closed form with the scene's xi (Table 1: 4 deg), or explicit; x
// places the lowest point on the surface (explicit: plus initial.x_m).
State ProfileContacts::Initial() {
  State s;
  if (scene_.initial.kind == InitialKind::kExplicit) {
    s = {0.0, scene_.initial.phi_rad, scene_.initial.xdot_m_s, scene_.initial.phidot_rad_s};
  } else {
    s = SmallAngleSteadyState(scene_, model::SolveClosedForm(ClosedFormParameters(scene_)));
  }
  const double sp = std::sin(s.phi), cp = std::cos(s.phi);
  double x = -kInf;
  for (int i = 0; i < n_; ++i)
    x = std::max(x, SurfaceHeight(U(i, sp, cp, 0.0)) - (a_[i] * sp + b_[i] * cp));
  s.x = x + (scene_.initial.kind == InitialKind::kExplicit ? scene_.initial.x_m : 0.0);
  return s;
}

std::optional<double> ProfileContacts::PointContact(int i, const State& s0, double t0, double ta,
                                                    double tb) {
  ++candidate_searches_;
  const double vs = scene_.speed_m_s;
  double tau = ta;
  State s = flight_(s0, tau);
  double sp = std::sin(s.phi), cp = std::cos(s.phi);
  double u = U(i, sp, cp, t0 + tau);
  long j = Seg(u);
  int guard = 0;
  while (tau < tb) {
    if (++guard > 100000) return std::nullopt;  // unreachable; never a hang
    // End of the piece: u reaches the segment's upper boundary (monotone u).
    double tau_end = tb;
    if (monotone_) {
      const double target = static_cast<double>(j + 1) * dc_;
      const double r = target - u;
      const double lo = tau + r / (vs + B_);
      if (lo < tb) {
        const double hi = std::min(tb, tau + r / (vs - B_));
        // Newton on u(tau) = target, u' = dY/dt + v_s > 0, kept inside [lo, hi].
        double x = std::clamp(tau + r / (vs + PYd(i, s, sp, cp)), lo, hi);
        for (int it = 0; it < 4; ++it) {
          const State sx = flight_(s0, x);
          const double spx = std::sin(sx.phi), cpx = std::cos(sx.phi);
          const double f = U(i, spx, cpx, t0 + x) - target;
          const double nx = std::clamp(x - f / (PYd(i, sx, spx, cpx) + vs), lo, hi);
          if (nx == x) break;
          x = nx;
        }
        tau_end = std::min(x, tb);
      }
    } else {
      const double d =
          std::min(static_cast<double>(j + 1) * dc_ - u, u - static_cast<double>(j) * dc_);
      tau_end = std::min(tb, tau + std::max(d, 0.0) / (vs + B_) + 1e-18);
    }
    const size_t jm = Mod(j);
    const double k = slope_[jm];
    const double K = Kz_ + std::fabs(k) * Ku_;
    while (true) {
      const double gap = PZ(i, s, sp, cp) - SegHeight(j, u);
      const double gd = PZd(i, s, sp, cp) - k * (PYd(i, s, sp, cp) + vs);
      if (gap <= 0 && gd < 0) return tau;
      const double gp = std::max(gap, 0.0);
      const double step =
          K > 0 ? (gd + std::sqrt(gd * gd + 2 * K * gp)) / K : (gd < 0 ? gp / -gd : kInf);
      if (tau + step >= tau_end) break;
      if (step <= 4e-16 * std::max(tau + t0, 1e-300) || (gd < 0 && gp <= 1e-22)) return tau + step;
      tau += step;
      s = flight_(s0, tau);
      sp = std::sin(s.phi);
      cp = std::cos(s.phi);
      u = U(i, sp, cp, t0 + tau);
    }
    tau = tau_end;
    if (tau >= tb) break;
    s = flight_(s0, tau);
    sp = std::sin(s.phi);
    cp = std::cos(s.phi);
    u = U(i, sp, cp, t0 + tau);
    j = monotone_ ? j + 1 : Seg(u);
  }
  return std::nullopt;
}

std::optional<Hit> ProfileContacts::NextContact(const State& s0, double t0, double horizon,
                                                const HeldContacts& held) {
  const double vs = scene_.speed_m_s;
  const double g = flight_.g();
  // Bounds over the flight (|sin|, |cos| <= 1; phi is linear in time).
  const double w2 = s0.phid * s0.phid;
  Kz_ = g + (amax_ + bmax_) * w2;
  Ku_ = (amax_ + bmax_) * w2;
  B_ = (amax_ + bmax_) * std::fabs(s0.phid);
  monotone_ = vs > 1.0001 * B_;
  const double h_seg = 2.0 * dc_ / (vs + B_);  // a fine step passes at most ~2-3 segments
  const double z_budget = 0.5e-6;              // and drops at most ~0.5 um more than it rises
  double tau = 0;
  while (tau < horizon) {
    const State s = flight_(s0, tau);
    const double sp = std::sin(s.phi), cp = std::cos(s.phi);
    double zmin = kInf;
    for (int i = 0; i < n_; ++i) zmin = std::min(zmin, a_[i] * sp + b_[i] * cp);
    zmin += s.x;
    // Coarse: lowest point vs highest surface point.
    const double clear = zmin - smax_;
    const double zd_lb = s.xd - (amax_ + bmax_) * std::fabs(s.phid);
    if (clear > 0) {
      const double d = (zd_lb + std::sqrt(zd_lb * zd_lb + 2 * Kz_ * clear)) / Kz_;
      if (d > h_seg) {
        tau = std::min(horizon, tau + d);
        continue;
      }
    }
    // Fine step [tau, tau1].
    const double h = std::min(h_seg, z_budget / std::max(std::fabs(zd_lb), 1e-3));
    const double tau1 = std::min(horizon, tau + h);
    const double hh = tau1 - tau;
    std::optional<double> best;
    int best_i = -1;
    for (int i = 0; i < n_; ++i) {
      const double z = s.x + a_[i] * sp + b_[i] * cp;
      const double zd = PZd(i, s, sp, cp);
      const double lb = z + std::min(0.0, zd * hh - 0.5 * Kz_ * hh * hh);
      if (lb > smax_) continue;
      const double u = U(i, sp, cp, t0 + tau);
      const long j0 = Seg(u - B_ * hh), j1 = Seg(u + (vs + B_) * hh) + 1;
      if (lb > RangeMax(j0, j1)) continue;
      const double end = best ? *best : tau1;
      const double start = held.Holds(i) ? std::max(tau, held.t_min_s) : tau;
      if (start > end) continue;
      if (auto r = PointContact(i, s0, t0, start, end)) {
        if (!best || *r < *best) {
          best = r;
          best_i = i;
        }
      }
    }
    if (best) return Hit{*best, best_i, 0.0};
    tau = tau1;
  }
  return std::nullopt;
}

double ProfileContacts::WorstGap(const State& s, double t, bool* approaching) const {
  const double vs = scene_.speed_m_s;
  const double sp = std::sin(s.phi), cp = std::cos(s.phi);
  double w = kInf;
  *approaching = false;
  for (int i = 0; i < n_; ++i) {
    const double u = U(i, sp, cp, t);
    const long j = Seg(u);
    const double gap = PZ(i, s, sp, cp) - SegHeight(j, u);
    if (gap < w) {
      w = gap;
      *approaching = PZd(i, s, sp, cp) - slope_[Mod(j)] * (PYd(i, s, sp, cp) + vs) < 0;
    }
  }
  return w;
}

std::vector<int> ProfileContacts::Closed(const State& pre, double t, const Hit& hit, double tol,
                                         double* deepest_m) const {
  std::vector<int> active;
  double deepest = 0, best_gap = kInf;
  int best_i = hit.who;
  const double sp = std::sin(pre.phi), cp = std::cos(pre.phi);
  for (int i = 0; i < n_; ++i) {
    const double z = PZ(i, pre, sp, cp);
    if (z - smax_ > tol) continue;
    const double gap = z - SurfaceHeight(U(i, sp, cp, t));
    if (gap <= tol) {
      active.push_back(i);
      deepest = std::max(deepest, -gap);
    }
    if (gap < best_gap) {
      best_gap = gap;
      if (hit.who < 0) best_i = i;
    }
  }
  if (active.empty()) active.push_back(best_i < 0 ? 0 : best_i);  // closed to rounding
  *deepest_m = deepest;
  return active;
}

// The facet normal of the counter surface at each contact (physics notes).
ContactSet ProfileContacts::Kinematics(const State& pre, const std::vector<int>& active,
                                       double t) const {
  const double vs = scene_.speed_m_s;
  const int p = static_cast<int>(active.size());
  ContactSet cs;
  cs.W_N.resize(2, p);
  cs.W_T.resize(2, p);
  cs.wN_hat.resize(p);
  cs.wT_hat.resize(p);
  const double sp = std::sin(pre.phi), cp = std::cos(pre.phi);
  for (int k = 0; k < p; ++k) {
    const int i = active[static_cast<size_t>(k)];
    const double sl = slope_[Mod(Seg(U(i, sp, cp, t)))], hn = std::sqrt(1 + sl * sl);
    const double nY = -sl / hn, nZ = 1 / hn, tY = 1 / hn, tZ = sl / hn;
    const double jY = -a_[i] * sp - b_[i] * cp, jZ = a_[i] * cp - b_[i] * sp;
    cs.W_N(0, k) = nZ;
    cs.W_T(0, k) = tZ;
    cs.W_N(1, k) = nY * jY + nZ * jZ;
    cs.W_T(1, k) = tY * jY + tZ * jZ;
    cs.wN_hat(k) = -(nY * -vs);
    cs.wT_hat(k) = -(tY * -vs);
  }
  return cs;
}

}  // namespace

std::unique_ptr<ContactModel> MakeProfileContacts(const Scene& scene, const Flight& flight,
                                                  RoughProfiles profiles, bool point_energy) {
  return std::make_unique<ProfileContacts>(scene, flight, std::move(profiles), point_energy);
}

}  // namespace roughvib::sim::internal
