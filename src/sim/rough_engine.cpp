// Many-contact engine of Section 4.4: N slider points (body-frame offsets a_i along the width,
// b_i = -l/2 + h_i vertically) against a periodic piecewise-linear counter surface S(u) moving
// at v_s. Free flight is exact (ballistic); the next contact is found without an all-pairs
// search per step:
//  1. coarse: the lowest slider point against the highest surface point, with a conservative
//     quadratic bound, jumps over the top of each flight;
//  2. fine: steps of at most `fine_segments` surface segments and a vertical budget; per point a
//     lower bound on its height over the step against the range maximum of the surface the
//     point can pass (sparse table, O(1)) selects the few candidates;
//  3. exact: conservative advancement per candidate on each linear surface segment (Newton for
//     the segment boundary crossing), as in the two-contact engine, to machine precision.
// Impacts: every point closed within numerics.contact_tolerance_m enters one Poisson-Coulomb
// impact (scalar law for one, Lemke LCPs for several; degenerate sets by the lexicographic rule).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>

#include "io/profile.h"
#include "model/closed_form.h"
#include "common/errors.h"
#include "sim/internal/impact.h"
#include "sim/internal/rough_engine.h"
#include "sim/rough.h"

namespace roughvib::sim {

Profile GenerateFromSpec(const ProfileSpec& spec, std::uint64_t seed) {
  ProfileGeneratorOptions o;
  o.kind = spec.generator == "slope-limited" ? ProfileGenerator::kSlopeLimited
                                             : ProfileGenerator::kUniform;
  o.points = spec.points;
  o.spacing_m = spec.spacing_m;
  o.half_range_m = spec.height_range_m;
  o.max_slope_deg = spec.max_slope_deg;
  return GenerateProfile(o, seed);
}

namespace {
std::shared_ptr<const Profile> Realise(const ProfileSpec& spec, std::uint64_t seed) {
  if (spec.generator != "file") return std::make_shared<const Profile>(GenerateFromSpec(spec, seed));
  const io::ProfileTrace t = io::ReadProfile(spec.file);
  auto p = std::make_shared<Profile>();
  p->spacing_m = t.spacing_m;
  p->height_m = t.height_m;
  p->origin = spec.file;
  return p;
}
}  // namespace

RoughProfiles RealiseProfiles(const Scene& s) {
  RoughProfiles r;
  r.slider = s.slider_profile ? s.slider_profile : Realise(s.contacts.profile, DeriveSeed(s.seed, 0, 0));
  r.counter = s.counter_profile ? s.counter_profile : Realise(s.surface.profile, DeriveSeed(s.seed, 0, 1));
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

namespace internal {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct State {
  double x = 0, phi = 0, xd = 0, phid = 0;
};

class RoughEngine {
 public:
  RoughEngine(const Scene& s, const SimulateOptions& o, RoughProfiles pr)
      : scene_(s), opt_(o), prof_(std::move(pr)) {
    const auto& b = s.body;
    g_ = s.load_N / b.mass_kg;
    const double l = b.kl * b.width_m;
    inertia_ = b.mass_kg * (b.width_m * b.width_m + l * l) / 12.0;  // J = m (w^2 + l^2) / 12
    Minv_ = Eigen::Vector2d(1.0 / b.mass_kg, 1.0 / inertia_);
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
    L_ = dc_ * static_cast<double>(M_);
    slope_.resize(S_.size());
    kmax_ = 0;
    for (long j = 0; j < M_; ++j) {
      slope_[static_cast<size_t>(j)] = (S_[static_cast<size_t>((j + 1) % M_)] - S_[static_cast<size_t>(j)]) / dc_;
      kmax_ = std::max(kmax_, std::fabs(slope_[static_cast<size_t>(j)]));
    }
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
    law_.eps_N = s.restitution.normal;
    law_.eps_T = s.restitution.tangential;
    law_.mu = s.friction;
    energy_ = o.point_energy || s.wear.cycles > 0;
    for (const auto& c : s.output.channels) want_[c] = true;
    const bool friction = s.friction > 0;
    built_ = {"body:slider-2dof",
              "contacts:profile-" + std::to_string(n_),
              "surface:" + std::string(s.surface.kind == SurfaceKind::kRough ? "rough-" : "profile-") +
                  std::to_string(M_) + "-periodic",
              "flight:exact",
              s.numerics.events == EventMethod::kExact ? "events:exact-envelope-pruned"
                                                       : "events:penetration-tolerance-fixed-step",
              friction ? "impact:poisson-coulomb" : "impact:poisson-frictionless",
              "impact:scalar-law",
              friction ? "impact:lcp-lemke-normal+friction" : "impact:lcp-lemke-normal"};
    if (friction) built_.push_back("tangential-unknowns");
    if (energy_) built_.push_back("energy:per-point");
    std::string outs = "outputs:";
    for (const auto& c : s.output.channels) outs += c + ",";
    if (s.output.impacts) outs += "impact-log,";
    outs.pop_back();
    built_.push_back(outs);
  }

  SimulationResult Run();

 private:
  static constexpr int kLevels = 13;  // ranges up to 4096 vertices; longer: the global maximum

  State Flight(const State& s0, double tau) const {
    State s = s0;
    s.x = s0.x + s0.xd * tau - 0.5 * g_ * tau * tau;
    s.xd = s0.xd - g_ * tau;
    s.phi = s0.phi + s0.phid * tau;
    return s;
  }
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
  double PZ(int i, const State& s, double sp, double cp) const { return s.x + a_[i] * sp + b_[i] * cp; }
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
  double Gap(int i, const State& s, double t) const {
    const double sp = std::sin(s.phi), cp = std::cos(s.phi);
    return PZ(i, s, sp, cp) - SurfaceHeight(U(i, sp, cp, t));
  }

  std::optional<double> PointContact(int i, const State& s0, double t0, double ta, double tb);
  std::optional<double> NextContact(const State& s0, double t0, double horizon, int* who);
  std::optional<double> NextContactTolerance(const State& s0, double t0, double horizon,
                                             double* penetration);
  void Sample(const State& s0, double t0, double t1);

  const Scene& scene_;
  const SimulateOptions& opt_;
  RoughProfiles prof_;
  double g_ = 0, inertia_ = 0, amax_ = 0, bmax_ = 0, dc_ = 0, L_ = 0, kmax_ = 0, smax_ = 0;
  double phase_ = 0;
  // Per-flight bounds: |Z''| <= Kz, |u''| <= Ku, |dY/dt| <= B.
  double Kz_ = 0, Ku_ = 0, B_ = 0;
  bool monotone_ = true;
  Eigen::Vector2d Minv_;
  int n_ = 0;
  long M_ = 0;
  std::vector<double> a_, b_, S_, slope_;
  std::vector<std::vector<double>> st_;
  internal::ImpactLaw law_;
  bool energy_ = false;
  std::map<std::string, bool> want_;
  std::vector<std::string> built_;
  SimulationResult result_;
  double next_sample_t_ = 0;
  long next_sample_k_ = 0;
  long candidate_searches_ = 0;
  // Sustained contact (Zeno accumulation resolved Moreau-like): the points of the last impact
  // search for their next contact only after t_min = numerics.rk4_step_s, and impact plastically.
  std::vector<char> sustained_;
  bool sustained_on_ = false;
  double t_min_ = 0;
};

// Earliest tau in [ta, tb] at which point i closes (gap <= 0 while approaching), flying from s0
// at absolute time t0. Conservative advancement on the linear piece of each segment the point
// passes: |gap''| <= Kz + |k_j| Ku, so gap(tau + d) >= gap + gap' d - K d^2 / 2 and no contact
// can happen before that bound's first root.
std::optional<double> RoughEngine::PointContact(int i, const State& s0, double t0, double ta,
                                                double tb) {
  ++candidate_searches_;
  const double vs = scene_.speed_m_s;
  double tau = ta;
  State s = Flight(s0, tau);
  double sp = std::sin(s.phi), cp = std::cos(s.phi);
  double u = U(i, sp, cp, t0 + tau);
  long j = Seg(u);
  int guard = 0;
  while (tau < tb) {
    if (++guard > 100000) return std::nullopt;  // unreachable; never a hang
    // End of the piece: u reaches the segment's upper boundary (monotone u) .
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
          const State sx = Flight(s0, x);
          const double spx = std::sin(sx.phi), cpx = std::cos(sx.phi);
          const double f = U(i, spx, cpx, t0 + x) - target;
          const double nx = std::clamp(x - f / (PYd(i, sx, spx, cpx) + vs), lo, hi);
          if (nx == x) break;
          x = nx;
        }
        tau_end = std::min(x, tb);
      }
    } else {
      const double d = std::min(static_cast<double>(j + 1) * dc_ - u, u - static_cast<double>(j) * dc_);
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
      const double step = K > 0 ? (gd + std::sqrt(gd * gd + 2 * K * gp)) / K
                                : (gd < 0 ? gp / -gd : kInf);
      if (tau + step >= tau_end) break;
      if (step <= 4e-16 * std::max(tau + t0, 1e-300) || (gd < 0 && gp <= 1e-22)) return tau + step;
      tau += step;
      s = Flight(s0, tau);
      sp = std::sin(s.phi);
      cp = std::cos(s.phi);
      u = U(i, sp, cp, t0 + tau);
    }
    tau = tau_end;
    if (tau >= tb) break;
    s = Flight(s0, tau);
    sp = std::sin(s.phi);
    cp = std::cos(s.phi);
    u = U(i, sp, cp, t0 + tau);
    j = monotone_ ? j + 1 : Seg(u);
  }
  return std::nullopt;
}

std::optional<double> RoughEngine::NextContact(const State& s0, double t0, double horizon,
                                               int* who) {
  const double vs = scene_.speed_m_s;
  // Bounds over the flight (|sin|, |cos| <= 1; phi is linear in time).
  const double w2 = s0.phid * s0.phid;
  Kz_ = g_ + (amax_ + bmax_) * w2;
  Ku_ = (amax_ + bmax_) * w2;
  B_ = (amax_ + bmax_) * std::fabs(s0.phid);
  monotone_ = vs > 1.0001 * B_;
  const double h_seg = 2.0 * dc_ / (vs + B_);  // a fine step passes at most ~2-3 segments
  const double z_budget = 0.5e-6;               // and drops at most ~0.5 um more than it rises
  double tau = 0;
  while (tau < horizon) {
    const State s = Flight(s0, tau);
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
      const double start = sustained_on_ && sustained_[static_cast<size_t>(i)] ? std::max(tau, t_min_) : tau;
      if (start > end) continue;
      if (auto r = PointContact(i, s0, t0, start, end)) {
        if (!best || *r < *best) {
          best = r;
          best_i = i;
        }
      }
    }
    if (best) {
      *who = best_i;
      return best;
    }
    tau = tau1;
  }
  return std::nullopt;
}

// The straightforward method (the paper's): fixed steps of rk4_step_s over every point, halved
// until the deepest interpenetration is within penetration_tolerance_m.
std::optional<double> RoughEngine::NextContactTolerance(const State& s0, double t0,
                                                        double horizon, double* penetration) {
  const double h = scene_.numerics.rk4_step_s;
  const double delta = scene_.numerics.penetration_tolerance_m;
  const double vs = scene_.speed_m_s;
  auto worst = [&](double tau, bool* approaching) {
    const State s = Flight(s0, tau);
    const double sp = std::sin(s.phi), cp = std::cos(s.phi);
    double w = kInf;
    *approaching = false;
    for (int i = 0; i < n_; ++i) {
      const double u = U(i, sp, cp, t0 + tau);
      const long j = Seg(u);
      const double gap = PZ(i, s, sp, cp) - SegHeight(j, u);
      if (gap < w) {
        w = gap;
        *approaching = PZd(i, s, sp, cp) - slope_[Mod(j)] * (PYd(i, s, sp, cp) + vs) < 0;
      }
    }
    return w;
  };
  double tau = 0;
  bool appr = false;
  while (tau < horizon) {
    const double next = std::min(tau + h, horizon);
    const double w = worst(next, &appr);
    if (w <= 0 && appr) {
      double lo = tau, hi = next, whi = w;
      while (whi < -delta) {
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

void RoughEngine::Sample(const State& s0, double t0, double t1) {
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
    next_sample_t_ = static_cast<double>(next_sample_k_) * dt;
  }
}

SimulationResult RoughEngine::Run() {
  using Clock = std::chrono::steady_clock;
  const auto wall0 = Clock::now();
  auto& sum = result_.summary;
  sum.built = built_;
  sum.profiles = {{"slider", ToJson(ComputeProfileStats(*prof_.slider, false))},
                  {"counter", ToJson(ComputeProfileStats(*prof_.counter, true))}};
  sum.profiles["slider"]["origin"] = prof_.slider->origin;
  sum.profiles["counter"]["origin"] = prof_.counter->origin;
  sum.profiles["seed"] = scene_.seed;
  const double T = scene_.duration_s;
  const double vs = scene_.speed_m_s;
  result_.series.dt_s = 1.0 / scene_.output.sample_rate_Hz;
  if (energy_) result_.point_energy_J.assign(static_cast<size_t>(n_), 0.0);
  phase_ = scene_.surface.phase_m;

  // Initial state: Section 4.3's small-angle closed form with the scene's xi (Table 1: 4 deg),
  // or explicit; x places the lowest point on the surface (explicit: plus initial.x_m).
  State s;
  if (scene_.initial.kind == InitialKind::kExplicit) {
    s = {0.0, scene_.initial.phi_rad, scene_.initial.xdot_m_s, scene_.initial.phidot_rad_s};
  } else {
    model::SliderParameters p;
    p.mass_kg = scene_.body.mass_kg;
    p.load_N = scene_.load_N;
    p.speed_m_s = vs;
    p.xi_rad = scene_.surface.xi_rad;
    p.eps = scene_.restitution.normal;
    p.kl = scene_.body.kl;
    p.kr = scene_.contacts.kr;
    p.width_m = scene_.body.width_m;
    const model::ClosedFormResult cf = model::SolveClosedForm(p);
    if (!cf.phi_E_small_angle_rad || !cf.xdot_E_rocking_m_s)
      throw ConfigError(scene_.source, "initial.kind",
                        std::string("the closed form has no steady rocking orbit (") +
                            model::RegimeName(cf.regime) + "): give an explicit initial state");
    s.phi = *cf.phi_E_small_angle_rad;
    s.xd = *cf.xdot_E_rocking_m_s;
    s.phid = *cf.phidot_E_rad_s;
  }
  {
    const double sp = std::sin(s.phi), cp = std::cos(s.phi);
    double x = -kInf;
    for (int i = 0; i < n_; ++i)
      x = std::max(x, SurfaceHeight(U(i, sp, cp, 0.0)) - (a_[i] * sp + b_[i] * cp));
    s.x = x + (scene_.initial.kind == InitialKind::kExplicit ? scene_.initial.x_m : 0.0);
  }

  const double half = 0.5 * T;
  std::vector<double> impact_times;
  std::vector<double> xdot_after;
  double t = 0;
  int short_flights = 0;
  const bool tolerance_events = scene_.numerics.events == EventMethod::kTolerance;
  const double ctol = scene_.numerics.contact_tolerance_m;
  int last_pct = -1;
  std::vector<int> active;
  sustained_.assign(static_cast<size_t>(n_), 0);
  t_min_ = scene_.numerics.rk4_step_s;
  int shrinking = 0;
  long sustained_phases = 0, sustained_impacts = 0, friction_fallbacks = 0;
  double projected_m = 0;  // total upward position projection (adds F * projected_m of energy)
  while (t < T) {
    double pen = 0;
    int who = -1;
    std::optional<double> hit = tolerance_events ? NextContactTolerance(s, t, T - t, &pen)
                                                 : NextContact(s, t, T - t, &who);
    const double tau = hit ? *hit : T - t;
    Sample(s, t, t + tau);
    const State pre = Flight(s, tau);
    const double t_hit = t + tau;
    if (!hit) {
      t = T;
      s = pre;
      break;
    }
    if (std::fabs(pre.phi) > std::numbers::pi / 4) {
      sum.regime = Regime::kUnstableRotation;
      sum.regime_time_s = t_hit;
      sum.message = "the slider tipped over (|phi| > pi/4)";
      t = t_hit;
      s = pre;
      break;
    }
    // Closed contacts.
    active.clear();
    double deepest = 0, best_gap = kInf;
    int best_i = who;
    const double tol = tolerance_events ? std::max(ctol, 0.0) : ctol;
    {
      const double sp = std::sin(pre.phi), cp = std::cos(pre.phi);
      for (int i = 0; i < n_; ++i) {
        const double z = PZ(i, pre, sp, cp);
        if (z - smax_ > tol) continue;
        const double gap = z - SurfaceHeight(U(i, sp, cp, t_hit));
        if (gap <= tol) {
          active.push_back(i);
          deepest = std::max(deepest, -gap);
        }
        if (gap < best_gap) {
          best_gap = gap;
          if (who < 0) best_i = i;
        }
      }
    }
    if (active.empty()) active.push_back(best_i < 0 ? 0 : best_i);  // closed to rounding
    deepest = std::max(deepest, pen);
    sum.max_penetration_m = std::max(sum.max_penetration_m, deepest);
    sum.max_concurrent_contacts = std::max<long>(sum.max_concurrent_contacts, static_cast<long>(active.size()));
    // Kinematics: the facet normal of the counter surface at each contact (physics notes).
    const int p = static_cast<int>(active.size());
    internal::ContactSet cs;
    cs.W_N.resize(2, p);
    cs.W_T.resize(2, p);
    cs.wN_hat.resize(p);
    cs.wT_hat.resize(p);
    {
      const double sp = std::sin(pre.phi), cp = std::cos(pre.phi);
      for (int k = 0; k < p; ++k) {
        const int i = active[static_cast<size_t>(k)];
        const double sl = slope_[Mod(Seg(U(i, sp, cp, t_hit)))], hn = std::sqrt(1 + sl * sl);
        const double nY = -sl / hn, nZ = 1 / hn, tY = 1 / hn, tZ = sl / hn;
        const double jY = -a_[i] * sp - b_[i] * cp, jZ = a_[i] * cp - b_[i] * sp;
        cs.W_N(0, k) = nZ;
        cs.W_T(0, k) = tZ;
        cs.W_N(1, k) = nY * jY + nZ * jZ;
        cs.W_T(1, k) = tY * jY + tZ * jZ;
        cs.wN_hat(k) = -(nY * -vs);
        cs.wT_hat(k) = -(tY * -vs);
      }
    }
    const Eigen::VectorXd qd = Eigen::Vector2d(pre.xd, pre.phid);
    const Eigen::VectorXd Minv = Minv_;
    // Zeno accumulation -> sustained contact: flights shrinking geometrically (a corner settling
    // on a facet under the load) would need infinitely many impacts. From the 5th consecutive
    // flight below t_min / 10 the points of the impacts are held Moreau-like: plastic
    // impacts (eps = 0) and no new contact search for them before t_min (the paper's 0.1 us
    // step), so sustained sliding costs one impact per t_min and penetrates at most
    // Kz t_min^2 / 2 (2.5e-10 m at Table 1's F/m), which the projection below removes.
    {
      // Any points: a corner settling, or two points rocking alternately with vanishing flights.
      if (tau < 0.1 * t_min_) {
        ++shrinking;
      } else if (!(sustained_on_ && tau <= 1.5 * t_min_)) {
        shrinking = 0;
        sustained_on_ = false;
        std::fill(sustained_.begin(), sustained_.end(), 0);
      }
      if (shrinking >= 5 && !sustained_on_) {
        sustained_on_ = true;
        ++sustained_phases;
      }
    }
    internal::ImpactLaw law = law_;
    if (sustained_on_) {
      law.eps_N = 0;
      law.eps_T = 0;
      ++sustained_impacts;
    }
    internal::ImpactOutcome out = internal::ResolveImpact(qd, Minv, cs, law);
    if (!out.failure.empty() && law.mu > 0 && p > 1) {
      // Glocker's frictional impact LCP can be infeasible for some multi-contact geometries
      // (Lemke ends on a secondary ray: no solution exists, not a solver failure). Such an
      // impact is resolved without friction and counted; the run reports how many.
      internal::ImpactLaw frictionless = law;
      frictionless.mu = 0;
      internal::ImpactOutcome retry = internal::ResolveImpact(qd, Minv, cs, frictionless);
      if (retry.failure.empty()) {
        out = std::move(retry);
        ++friction_fallbacks;
      }
    }
    if (!out.failure.empty()) {
      std::ostringstream m;
      m.precision(17);
      m << "post-impact check failed at t = " << t_hit << " s (" << p << " contacts): " << out.failure
        << " state before the impact: x = " << pre.x << " m, phi = " << pre.phi
        << " rad, xdot = " << pre.xd << " m/s, phidot = " << pre.phid << " rad/s";
      sum.regime = Regime::kImpactCheckFailed;
      sum.regime_time_s = t_hit;
      sum.message = m.str();
      t = t_hit;
      s = pre;
      break;
    }
    ++sum.impacts;
    if (out.lcp_size > 0) {
      sum.lcp_sizes[out.lcp_size] += 2;
      sum.lcp_pivots += out.pivots;
      sum.max_lcp_residual = std::max(sum.max_lcp_residual, out.residual);
    }
    sum.sticks += out.sticks;
    if (energy_) {
      // W_i = -sum_phases Lambda_i . (g_dot_start + g_dot_end) / 2 (derivation: sim/rough.h).
      const Eigen::VectorXd gN_S = cs.W_N.transpose() * qd + cs.wN_hat;
      const Eigen::VectorXd gT_S = cs.W_T.transpose() * qd + cs.wT_hat;
      const Eigen::VectorXd qd_C =
          qd + Minv.asDiagonal() * (cs.W_N * out.LN_C + cs.W_T * out.LT_C);
      const Eigen::VectorXd gN_C = cs.W_N.transpose() * qd_C + cs.wN_hat;
      const Eigen::VectorXd gT_C = cs.W_T.transpose() * qd_C + cs.wT_hat;
      const Eigen::VectorXd gN_E = cs.W_N.transpose() * out.qdot_E + cs.wN_hat;
      const Eigen::VectorXd gT_E = cs.W_T.transpose() * out.qdot_E + cs.wT_hat;
      for (int k = 0; k < p; ++k) {
        const double w = -(out.LN_C(k) * (gN_S(k) + gN_C(k)) + out.LT_C(k) * (gT_S(k) + gT_C(k)) +
                           out.LN_E(k) * (gN_C(k) + gN_E(k)) + out.LT_E(k) * (gT_C(k) + gT_E(k))) /
                         2;
        result_.point_energy_J[static_cast<size_t>(active[static_cast<size_t>(k)])] += w;
      }
    }
    s = pre;
    s.xd = out.qdot_E(0);
    s.phid = out.qdot_E(1);
    if (deepest > 0) {  // project out the (tolerated) interpenetration
      s.x += deepest;
      projected_m += deepest;
    }
    if (sustained_on_)  // the cluster held in sustained contact grows with each impact
      for (int i : active) sustained_[static_cast<size_t>(i)] = 1;
    if (scene_.output.impacts)
      result_.impacts.push_back(internal::MakeImpactRecord(t_hit, active, out, deepest, s.xd, s.phid));
    if (t_hit >= half) {
      impact_times.push_back(t_hit);
      xdot_after.push_back(s.xd);
    }
    // Persistent contact: a long run of vanishing flights (contacts that never open).
    if (tau < 1e-12) ++short_flights;
    else short_flights = 0;
    if (short_flights >= 200) {
      sum.regime = Regime::kPersistentContact;
      sum.regime_time_s = t_hit;
      std::ostringstream m;
      m << "contacts stay closed from t = " << t_hit << " s: 200 impacts in a row with flights "
        << "below 1e-12 s";
      sum.message = m.str();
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
    if (opt_.progress) {
      const int pct = static_cast<int>(100 * t / T);
      if (pct != last_pct) {
        std::fprintf(stderr, "\rsimulate: %3d%%  %ld impacts", pct, sum.impacts);
        last_pct = pct;
      }
    }
  }
  if (opt_.progress) std::fprintf(stderr, "\rsimulate: 100%%  %ld impacts\n", sum.impacts);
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
  }
  if (!xdot_after.empty()) {
    double acc = 0;
    for (double v : xdot_after) acc += v;
    sum.xdot_E_m_s = acc / static_cast<double>(xdot_after.size());
  }
  if (tolerance_events && sum.max_penetration_m > scene_.numerics.penetration_tolerance_m * (1 + 1e-9))
    sum.warnings.push_back("penetration exceeded the tolerance (step halving stopped at 1e-18 s)");
  sum.profiles["candidate_searches"] = candidate_searches_;
  sum.profiles["sustained_contact_phases"] = sustained_phases;
  sum.profiles["sustained_contact_impacts"] = sustained_impacts;
  sum.profiles["frictionless_fallbacks"] = friction_fallbacks;
  sum.profiles["projected_m"] = projected_m;
  if (friction_fallbacks > 0)
    sum.warnings.push_back(std::to_string(friction_fallbacks) +
                           " multi-contact impacts whose frictional LCP has no solution (Lemke: "
                           "secondary ray) resolved without friction");
  if (sustained_phases > 0)
    sum.warnings.push_back(std::to_string(sustained_phases) +
                           " Zeno accumulations held as sustained contact (" +
                           std::to_string(sustained_impacts) +
                           " plastic impacts, one per numerics.rk4_step_s)");
  sum.wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  return std::move(result_);
}

}  // namespace

SimulationResult SimulateRough(const Scene& scene, const SimulateOptions& options) {
  RoughEngine e(scene, options, RealiseProfiles(scene));
  return e.Run();
}

}  // namespace internal
}  // namespace roughvib::sim
