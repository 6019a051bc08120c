#include "sim/internal/event_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "common/errors.h"
#include "common/format.h"
#include "common/progress.h"
#include "model/laws.h"
#include "sim/limits.h"

namespace roughvib::sim::internal {

namespace {

// Uniform sampling of the flights: t_k = k dt up to duration_s, the channels the scene asks for.
class Sampler {
 public:
  Sampler(const Scene& scene, const SimulateOptions& options, const Flight& flight,
          TimeSeries* series)
      : T_(scene.duration_s), flight_(flight), series_(series) {
    series_->dt_s = 1.0 / scene.output.sample_rate_Hz;
    for (const auto& c : scene.output.channels) want_[c] = true;
    on_ = options.keep_series && !want_.empty();
    // Reserved exactly (the budget counted these bytes, sim/limits.h): no growth by doubling,
    // whose reallocation holds 3x the series at its peak. One more for the grid's rounding.
    if (on_)
      for (const auto& [c, on] : want_)
        series_->channels[c].reserve(static_cast<std::size_t>(SeriesSamples(scene)) + 1);
  }
  // The samples in [t0, t1) of the flight from s0 at t0.
  void Flight(const State& s0, double t0, double t1) {
    if (!on_) return;
    const double dt = series_->dt_s;
    auto& ch = series_->channels;
    while (next_t_ < t1 && next_t_ <= T_) {
      const State s = flight_(s0, next_t_ - t0);
      if (want_.count("x")) ch["x"].push_back(s.x);
      if (want_.count("phi")) ch["phi"].push_back(s.phi);
      if (want_.count("xdot")) ch["xdot"].push_back(s.xd);
      if (want_.count("phidot")) ch["phidot"].push_back(s.phid);
      ++next_k_;
      next_t_ = static_cast<double>(next_k_) * dt;
    }
  }

 private:
  double T_;
  const internal::Flight& flight_;
  TimeSeries* series_;
  std::map<std::string, bool> want_;
  bool on_ = false;
  double next_t_ = 0;
  long next_k_ = 0;
};

// A stop: the regime, when it began and why.
struct Stop {
  Regime regime;
  double time_s;
  std::string message;
};

// Zeno accumulation and persistent contact (ZenoRule, engine.h).
class ZenoHandling {
 public:
  ZenoHandling(ZenoRule rule, int points, double t_min_s)
      : rule_(rule), held_(static_cast<std::size_t>(points), 0) {
    held_view_.t_min_s = t_min_s;
  }

  const HeldContacts& held() const { return held_view_; }

  // Before resolving an impact after a flight of tau: the impact law to use. kSustain: from the
  // 5th consecutive flight below t_min / 10 the points of the impacts are held Moreau-like:
  // plastic impacts (eps = 0) and no new contact search for them before t_min (the paper's
  // 0.1 us step), so sustained sliding costs one impact per t_min and penetrates at most
  // Kz t_min^2 / 2 (2.5e-10 m at Table 1's F/m), which the position projection removes.
  ImpactLaw Law(const ImpactLaw& base, double tau) {
    if (rule_ != ZenoRule::kSustain) return base;
    const double t_min = held_view_.t_min_s;
    // Any points: a corner settling, or two points rocking alternately with vanishing flights.
    if (tau < 0.1 * t_min) {
      ++sustain_shrinking_;
    } else if (!(sustained_on_ && tau <= 1.5 * t_min)) {
      sustain_shrinking_ = 0;
      sustained_on_ = false;
      std::fill(held_.begin(), held_.end(), 0);
      held_view_.held = nullptr;
    }
    if (sustain_shrinking_ >= 5 && !sustained_on_) {
      sustained_on_ = true;
      held_view_.held = &held_;
      ++sustained_phases_;
    }
    ImpactLaw law = base;
    if (sustained_on_) {
      law.eps_N = 0;
      law.eps_T = 0;
      ++sustained_impacts_;
    }
    return law;
  }

  // After an impact at t_hit that ended a flight of tau starting at t_prev: the cluster held in
  // sustained contact grows by the impact's contacts; a stop rule may end the run.
  std::optional<Stop> After(double tau, double t_prev, double t_hit, const std::vector<int>& active,
                            const ImpactOutcome& out, double vref, long impacts) {
    if (rule_ == ZenoRule::kSustain) {
      if (sustained_on_) {
        for (int i : active) held_[static_cast<std::size_t>(i)] = 1;
        // Every point of a contact set (3 or more points: a ball or a slider's pair slides held,
        // which is what the rule is for) held: the body rests on the surface, and each further
        // step is an impact of all its points (an LCP of 3 x points; 400 points: seconds each).
        if (held_.size() >= 3 &&
            std::all_of(held_.begin(), held_.end(), [](char h) { return h != 0; })) {
          std::ostringstream m;
          m << "contacts stay closed from t = " << FormatNumber(t_hit) << " s: all " << held_.size()
            << " contact points held in sustained contact (the body rests on the surface)";
          return Stop{Regime::kPersistentContact, t_hit, m.str()};
        }
      }
      // Persistent contact: a long run of vanishing flights (contacts that never open).
      if (tau < 1e-12)
        ++short_flights_;
      else
        short_flights_ = 0;
      if (short_flights_ >= 200) {
        std::ostringstream m;
        m << "contacts stay closed from t = " << FormatNumber(t_hit)
          << " s: 200 impacts in a row with flights "
          << "below 1e-12 s";
        return Stop{Regime::kPersistentContact, t_hit, m.str()};
      }
      return std::nullopt;
    }
    // kStop. A flight much shorter than the ones before it, repeatedly, is persistent contact
    // when the contacts leave with (almost) no separation velocity, and Zeno accumulation when
    // the flights shrink geometrically.
    const double flight = tau;
    const double sep = out.gN_E.minCoeff();
    if (impacts > 1 && flight < 1e-9 * std::max(t_hit, 1e-300))
      ++short_flights_;
    else
      short_flights_ = 0;
    if (flight < 0.999 * last_flight_) {
      if (shrinking_++ == 0) shrink_start_t_ = t_prev;  // the previous impact
    } else {
      shrinking_ = 0;
    }
    last_flight_ = flight;
    const bool stuck =
        short_flights_ >= 3 || (sep < 1e-12 * vref && impacts > 1 && flight < 1e-6 * t_hit);
    if (!(stuck || (shrinking_ >= 60 && flight < 1e-6 * t_hit))) return std::nullopt;
    // Flights that shrank impact after impact are Zeno accumulation (a ball settling on a ramp:
    // in the ramp's frame a bouncing ball with restitution eps); otherwise the contact simply
    // stayed closed.
    const bool zeno = shrinking_ >= 10;
    std::ostringstream msg;
    if (zeno) {
      msg << "impacts accumulate from t = " << FormatNumber(shrink_start_t_) << " s: " << shrinking_
          << " flights in a row shrinking towards zero, then the contact persists (t = "
          << FormatNumber(t_hit) << " s)";
    } else {
      msg << "a contact stays closed from t = " << FormatNumber(t_hit)
          << " s: it leaves each impact with no separation velocity";
    }
    return Stop{zeno ? Regime::kZeno : Regime::kPersistentContact, zeno ? shrink_start_t_ : t_hit,
                msg.str()};
  }

  void Count(SimulationSummary& sum) const {
    sum.sustained_contact_phases = sustained_phases_;
    sum.sustained_contact_impacts = sustained_impacts_;
  }
  // Whether impacts are being held as sustained contact now.
  bool sustaining() const { return sustained_on_; }
  void Finish(SimulationSummary& sum) const {
    if (sustained_phases_ > 0)
      sum.warnings.push_back(
          std::to_string(sustained_phases_) + " Zeno accumulations held as sustained contact (" +
          std::to_string(sustained_impacts_) + " plastic impacts, one per numerics.rk4_step_s)");
  }

 private:
  ZenoRule rule_;
  // kStop
  int short_flights_ = 0, shrinking_ = 0;
  double last_flight_ = kInf, shrink_start_t_ = 0;
  // kSustain
  int sustain_shrinking_ = 0;
  bool sustained_on_ = false;
  std::vector<char> held_;
  HeldContacts held_view_;
  long sustained_phases_ = 0, sustained_impacts_ = 0;
};

// The run's bounds while it goes (sim/limits.h): the impact log's share of the memory budget,
// the impact rate against numerics.max_impacts, and the wall time.
class Guards {
 public:
  using Clock = std::chrono::steady_clock;
  Guards(const Scene& scene, const SimulateOptions& options, Clock::time_point wall0)
      : scene_(scene),
        options_(options),
        wall0_(wall0),
        log_share_(ImpactLogShareBytes(EstimateMemory(scene, options), options)),
        rate_from_(std::max<double>(static_cast<double>(options.rate_check_impacts),
                                    static_cast<double>(scene.numerics.max_impacts) / 1000.0)) {}

  // After an impact record was kept: throws ConfigError (output.impacts) once the log passes
  // its share, naming the count reached.
  void Logged(const ImpactRecord& r, long records) {
    log_bytes_ += ImpactRecordBytes(r.contacts.capacity());
    if (log_bytes_ > log_share_)
      throw ConfigError(scene_.source.empty() ? "scene" : scene_.source, "output.impacts",
                        ImpactLogLimitMessage(records, log_bytes_, log_share_, options_));
  }

  // After impact number `impacts` at t_hit: a stop when the rate so far cannot reach duration_s
  // within numerics.max_impacts (impacts x duration_s / t_hit past it), or the wall time is
  // spent (checked every 256 impacts: a clock read costs ~20 ns, an impact ~0.1-10 us).
  std::optional<Stop> After(long impacts, double t_hit) {
    const double T = scene_.duration_s, n = static_cast<double>(impacts);
    const auto budget = static_cast<double>(scene_.numerics.max_impacts);
    if (n >= rate_from_ && n < budget && n * T > budget * t_hit) {
      std::ostringstream m;
      m << "numerics.max_impacts = " << scene_.numerics.max_impacts
        << " cannot reach duration_s: " << impacts << " impacts in the first "
        << FormatNumber(t_hit, 3) << " s (" << FormatNumber(n / t_hit, 3)
        << " per second, mean flight " << FormatNumber(t_hit / n, 3) << " s) project to "
        << FormatNumber(n * T / t_hit, 3) << " over duration_s = " << FormatNumber(T)
        << " s; raise numerics.max_impacts or shorten duration_s";
      return Stop{Regime::kImpactBudget, t_hit, m.str()};
    }
    if (impacts % 256 == 0) return WallStop(t_hit);
    return std::nullopt;
  }

  // The wall-time stop (SimulateOptions::max_wall_s), at simulated time t.
  std::optional<Stop> WallStop(double t) const {
    if (!(options_.max_wall_s > 0)) return std::nullopt;
    const double wall = std::chrono::duration<double>(Clock::now() - wall0_).count();
    if (wall < options_.max_wall_s) return std::nullopt;
    std::ostringstream m;
    m << "the wall-time budget of " << FormatNumber(options_.max_wall_s)
      << " s was spent at t = " << FormatNumber(t, 3)
      << " s of duration_s = " << FormatNumber(scene_.duration_s)
      << " s; at this pace the run needs about "
      << FormatNumber(wall * scene_.duration_s / std::max(t, 1e-300), 3)
      << " s: shorten duration_s or raise the wall-time limit (simulate --max-wall-s)";
    return Stop{Regime::kWallBudget, t, m.str()};
  }

 private:
  const Scene& scene_;
  const SimulateOptions& options_;
  Clock::time_point wall0_;
  double log_share_, rate_from_;
  double log_bytes_ = 0;
};

// The interpenetration beyond which a run ends: 100 tolerances (1 um by default, a quarter of
// the 4 um sawtooth's tooth, the height of the rough profiles' asperities). The contact model no
// longer describes such a body: it has sunk into the surface (a load the sustained-contact step
// cannot hold, Kz t_min^2 / 2 past the tolerance) or the event search lost the contact.
constexpr double kPenetrationStopFactor = 100.0;

std::string FailureMessage(const std::string& what, const State& s, double t,
                           std::size_t contacts) {
  std::ostringstream m;
  m << "post-impact check failed at t = " << FormatExact(t) << " s (" << contacts
    << (contacts == 1 ? " contact" : " contacts") << "): " << what
    << " state before the impact: x = " << FormatExact(s.x) << " m, phi = " << FormatExact(s.phi)
    << " rad, xdot = " << FormatExact(s.xd) << " m/s, phidot = " << FormatExact(s.phid) << " rad/s";
  return m.str();
}

// Means over the impacts in the second half of the run (SimulationSummary), kept as running
// sums: O(1) memory whatever the impact count (the same values, in the same order of
// summation, as over stored lists).
class SecondHalf {
 public:
  void Add(double t_s, double xdot_m_s) {
    if (n_ > 0) {
      const double d = t_s - last_;
      lo_ = std::min(lo_, d);
      hi_ = std::max(hi_, d);
    } else {
      first_ = t_s;
    }
    last_ = t_s;
    acc_ += xdot_m_s;
    ++n_;
  }
  void Finish(SimulationSummary& sum) const {
    if (n_ >= 2) {
      sum.impact_period_s = (last_ - first_) / static_cast<double>(n_ - 1);
      sum.periodic = (hi_ - lo_) <= 1e-6 * *sum.impact_period_s;
    }
    if (n_ > 0) sum.xdot_E_m_s = acc_ / static_cast<double>(n_);
  }

 private:
  long n_ = 0;
  double first_ = 0, last_ = 0, lo_ = kInf, hi_ = 0, acc_ = 0;
};

// Poisson's law with Coulomb friction at the closed contacts; `rule` says what a multi-contact
// impact whose frictional LCP has no solution becomes (InfeasibleFrictionRule).
ImpactOutcome Resolve(const Eigen::VectorXd& qd, const Eigen::VectorXd& Minv, const ContactSet& cs,
                      const ImpactLaw& law, InfeasibleFrictionRule rule, long* fallbacks) {
  ImpactOutcome out = ResolveImpact(qd, Minv, cs, law);
  if (!out.failure.empty() && law.mu > 0 && cs.W_N.cols() > 1 &&
      rule == InfeasibleFrictionRule::kFrictionless) {
    // Glocker's frictional impact LCP can be infeasible for some multi-contact geometries
    // (Lemke ends on a secondary ray: no solution exists, not a solver failure). Such an
    // impact is resolved without friction and counted; the run reports how many.
    ImpactLaw frictionless = law;
    frictionless.mu = 0;
    ImpactOutcome retry = ResolveImpact(qd, Minv, cs, frictionless);
    if (retry.failure.empty()) {
      out = std::move(retry);
      ++*fallbacks;
    }
  }
  return out;
}

// A resolved impact in the run's statistics.
void Book(const ImpactOutcome& out, SimulationSummary& sum) {
  ++sum.impacts;
  if (out.lcp_size > 0) {
    sum.lcp_sizes[out.lcp_size] += 2;  // compression and expansion
    sum.lcp_pivots += out.pivots;
    sum.max_lcp_residual = std::max(sum.max_lcp_residual, out.residual);
  }
  sum.sticks += out.sticks;
}

// The run's warnings about its numerics (after the model's own, SimulationSummary::warnings).
void Warn(const Scene& scene, const ZenoHandling& zeno, double first_exceedance_s,
          SimulationSummary& sum) {
  if (sum.penetration_exceedances > 0) {
    std::ostringstream m;
    m << sum.penetration_exceedances
      << " impacts penetrated deeper than numerics.penetration_tolerance_m ("
      << FormatNumber(scene.numerics.penetration_tolerance_m, 3)
      << " m), the first at t = " << FormatNumber(first_exceedance_s, 3) << " s, the deepest "
      << FormatNumber(sum.max_penetration_m, 3) << " m"
      << (scene.numerics.events == EventMethod::kTolerance ? " (step halving stopped at 1e-18 s)"
          : sum.sustained_contact_phases > 0
              ? " (contacts held in sustained contact sink up to (F/m) numerics.rk4_step_s^2 / 2 "
                "between "
                "their impacts: a smaller rk4_step_s holds them closer)"
              : "");
    sum.warnings.push_back(m.str());
  }
  if (sum.frictionless_fallbacks > 0)
    sum.warnings.push_back(std::to_string(sum.frictionless_fallbacks) +
                           " multi-contact impacts whose frictional LCP has no solution (Lemke: "
                           "secondary ray) resolved without friction");
  zeno.Finish(sum);
}

// The inverse generalised mass: 1/m, and 1/J for a slider (J = m (w^2 + l^2) / 12).
Eigen::VectorXd InverseMass(const Scene& scene, int dof) {
  Eigen::VectorXd Minv(dof);
  Minv(0) = 1.0 / scene.body.mass_kg;
  if (dof == 2) {
    const double l = scene.body.kl * scene.body.width_m;
    Minv(1) = 1.0 / (scene.body.mass_kg * (scene.body.width_m * scene.body.width_m + l * l) /
                     12.0);  // J = m (w^2 + l^2) / 12
  }
  return Minv;
}

// Post-check of every impact, independent of the search that found it: each closed contact
// lies on the true counter surface at its own abscissa (ContactModel::TrueGap), within
// `gap_limit` above it. A contact found on a surface piece it is not over (a sawtooth ramp
// extended past its cliff) would be H above the surface. Fills `gaps` (per closed contact, up to
// the first that fails).
std::optional<Stop> CheckClosedGaps(const ContactModel& model, const State& pre, double t_hit,
                                    const std::vector<int>& active, double gap_limit,
                                    std::vector<double>& gaps, SimulationSummary& sum) {
  gaps.assign(active.size(), 0.0);
  for (std::size_t k = 0; k < active.size(); ++k) {
    gaps[k] = model.TrueGap(pre, t_hit, active[k]);
    sum.max_contact_gap_m = std::max(sum.max_contact_gap_m, gaps[k]);
    if (gaps[k] > gap_limit) {
      std::ostringstream m;
      m << "contact " << active[k] << " closed " << FormatNumber(gaps[k])
        << " m above the counter surface (allowed " << FormatNumber(gap_limit)
        << " m: numerics.contact_tolerance_m, or the penetration tolerance of tolerance events).";
      return Stop{Regime::kImpactCheckFailed, t_hit,
                  FailureMessage(m.str(), pre, t_hit, active.size())};
    }
  }
  return std::nullopt;
}

// Interpenetration `deepest` at an impact, every event mode: counted past the tolerance (the
// first at *first_exceedance_s), the end of the run past kPenetrationStopFactor tolerances.
std::optional<Stop> CheckPenetration(double deepest, double t_hit, const Scene& scene,
                                     const Flight& flight, const ZenoHandling& zeno,
                                     const State& pre, std::size_t contacts, SimulationSummary& sum,
                                     double* first_exceedance_s) {
  const double pen_tol = scene.numerics.penetration_tolerance_m;
  if (!(deepest > pen_tol * (1 + 1e-9))) return std::nullopt;
  if (sum.penetration_exceedances++ == 0) *first_exceedance_s = t_hit;
  if (!(deepest > kPenetrationStopFactor * pen_tol)) return std::nullopt;
  std::ostringstream m;
  m << "interpenetration " << FormatNumber(deepest) << " m at t = " << FormatNumber(t_hit)
    << " s, more than " << FormatNumber(kPenetrationStopFactor)
    << " x numerics.penetration_tolerance_m (" << FormatNumber(pen_tol) << " m)";
  if (zeno.sustaining()) {
    const double step = scene.numerics.rk4_step_s;
    m << ": contacts held in sustained contact sink up to (F/m) t_min^2 / 2 = "
      << FormatNumber(0.5 * flight.g() * step * step) << " m per numerics.rk4_step_s ("
      << FormatNumber(step) << " s); the load holds the body on the surface";
    return Stop{Regime::kPersistentContact, t_hit, m.str()};
  }
  m << ": the event search lost the contact";
  return Stop{Regime::kImpactCheckFailed, t_hit, FailureMessage(m.str(), pre, t_hit, contacts)};
}

// The run's end in the summary: how a run that met no stop rule ended, the second half's means,
// the counters, the models' and the numerics' warnings, the wall time.
void FinishSummary(const Scene& scene, ContactModel& model, const ZenoHandling& zeno,
                   const SecondHalf& second_half, double first_exceedance_s,
                   SimulationResult& result) {
  auto& sum = result.summary;
  if (sum.regime == Regime::kBouncing) {
    sum.regime_time_s = scene.duration_s;
    if (sum.impacts == 0) {
      sum.regime = Regime::kNoImpacts;
      sum.message = "no impact within duration_s (the flight is longer)";
    } else {
      sum.message = "ran to duration_s";
    }
  }
  second_half.Finish(sum);
  zeno.Count(sum);
  model.Finish(result);
  Warn(scene, zeno, first_exceedance_s, sum);
}

}  // namespace

std::optional<Hit> ToleranceEventSearch(const ContactModel& model, const Flight& flight,
                                        const State& s0, double t0, double horizon, double step_s,
                                        double tolerance_m) {
  auto worst = [&](double tau, bool* approaching) {
    return model.WorstGap(flight(s0, tau), t0 + tau, approaching);
  };
  double tau = 0;
  bool appr = false;
  while (tau < horizon) {
    const double next = std::min(tau + step_s, horizon);
    const double w = worst(next, &appr);
    if (w <= 0 && appr) {
      double lo = tau, hi = next, whi = w;
      while (whi < -tolerance_m) {  // halve the step until the interpenetration is within tolerance
        const double mid = 0.5 * (lo + hi);
        const double wm = worst(mid, &appr);
        if (wm > 0 || !appr)
          lo = mid;
        else {
          hi = mid;
          whi = wm;
        }
        if (hi - lo < 1e-18) break;
      }
      return Hit{hi, -1, -whi};
    }
    tau = next;
  }
  return std::nullopt;
}

SimulationResult RunEventLoop(const Scene& scene, const SimulateOptions& options,
                              ContactModel& model, const Flight& flight, const LoopPolicy& policy) {
  using Clock = std::chrono::steady_clock;
  const auto wall0 = Clock::now();
  SimulationResult result;
  auto& sum = result.summary;
  sum.built = model.Built();
  const double T = scene.duration_s;
  const bool slider = model.dof() == 2;
  const bool tolerance_events = scene.numerics.events == EventMethod::kTolerance;
  const double ctol = scene.numerics.contact_tolerance_m;
  // The post-check's limit on a closed contact's gap above the true surface: the contact
  // tolerance (exact events locate contacts to rounding), and with tolerance events the
  // tolerance they step to.
  const double gap_limit =
      tolerance_events ? std::max(ctol, scene.numerics.penetration_tolerance_m) : ctol;
  double first_exceedance_s = 0;
  Sampler sample(scene, options, flight, &result.series);
  ImpactLaw base_law;
  base_law.eps_N = scene.restitution.normal;
  base_law.eps_T = scene.restitution.tangential;
  base_law.mu = scene.friction;
  const Eigen::VectorXd Minv = InverseMass(scene, model.dof());
  // Reference speed of the stop rule's "no separation velocity": the surface's v_v = v_s tan(xi).
  const double v_v = model::VerticalVelocity(scene.speed_m_s, scene.surface.xi_rad);  // Eq. (1)
  ZenoHandling zeno(policy.zeno, model.points(), scene.numerics.rk4_step_s);
  const ProgressReporter progress(options.progress, "simulate");
  Guards guards(scene, options, wall0);

  State s = model.Initial();
  const double half = 0.5 * T;
  SecondHalf second_half;
  std::vector<double> gaps;
  std::vector<int> active;
  double t = 0;
  int last_pct = -1;
  auto stop = [&](const Stop& st) {
    sum.regime = st.regime;
    sum.regime_time_s = st.time_s;
    sum.message = st.message;
  };
  while (t < T) {
    const std::optional<Hit> hit =
        tolerance_events
            ? ToleranceEventSearch(model, flight, s, t, T - t, scene.numerics.rk4_step_s,
                                   scene.numerics.penetration_tolerance_m)
            : model.NextContact(s, t, T - t, zeno.held());
    const double tau = hit ? hit->tau : T - t;
    sample.Flight(s, t, t + tau);
    const State pre = flight(s, tau);
    const double t_hit = t + tau;
    if (!hit) {
      t = T;
      s = pre;
      break;
    }
    // Checks before the impact is resolved: a stop leaves the body at its pre-impact state.
    std::optional<Stop> failed;
    double deepest = 0;
    if (slider && std::fabs(pre.phi) > std::numbers::pi / 4) {
      failed = Stop{Regime::kUnstableRotation, t_hit, "the slider tipped over (|phi| > pi/4)"};
    } else {
      active = model.Closed(pre, t_hit, *hit, ctol, &deepest);
      deepest = std::max(deepest, hit->penetration_m);
      sum.max_penetration_m = std::max(sum.max_penetration_m, deepest);
      failed = CheckClosedGaps(model, pre, t_hit, active, gap_limit, gaps, sum);
      if (!failed)
        failed = CheckPenetration(deepest, t_hit, scene, flight, zeno, pre, active.size(), sum,
                                  &first_exceedance_s);
    }
    ImpactOutcome out;
    Eigen::VectorXd qd(model.dof());
    ContactSet cs;
    if (!failed) {
      sum.max_concurrent_contacts =
          std::max<long>(sum.max_concurrent_contacts, static_cast<long>(active.size()));
      cs = model.Kinematics(pre, active, t_hit);
      qd(0) = pre.xd;
      if (slider) qd(1) = pre.phid;
      out = Resolve(qd, Minv, cs, zeno.Law(base_law, tau), policy.infeasible_friction,
                    &sum.frictionless_fallbacks);
      if (!out.failure.empty())
        failed = Stop{Regime::kImpactCheckFailed, t_hit,
                      FailureMessage(out.failure, pre, t_hit, active.size())};
    }
    if (failed) {
      stop(*failed);
      t = t_hit;
      s = pre;
      break;
    }
    Book(out, sum);
    model.Impacted(qd, Minv, cs, out, active, result);
    s = pre;
    s.xd = out.qdot_E(0);
    if (slider) s.phid = out.qdot_E(1);
    if (policy.project_penetration &&
        deepest > 0) {  // project out the (tolerated) interpenetration
      s.x += deepest;
      sum.projected_m += deepest;  // adds F * projected_m of energy
    }
    if (scene.output.impacts) {
      result.impacts.push_back(
          MakeImpactRecord(t_hit, active, out, deepest, pre, std::move(gaps), s.xd, s.phid));
      guards.Logged(result.impacts.back(), static_cast<long>(result.impacts.size()));
    }
    if (t_hit >= half) second_half.Add(t_hit, s.xd);
    const double vref = std::fabs(v_v) + std::fabs(qd(0)) + 1e-300;
    if (auto st = zeno.After(tau, t, t_hit, active, out, vref, sum.impacts)) {
      stop(*st);
      t = t_hit;
      break;
    }
    if (auto st = guards.After(sum.impacts, t_hit)) {
      stop(*st);
      t = t_hit;
      break;
    }
    if (sum.impacts >= scene.numerics.max_impacts) {
      stop(Stop{Regime::kImpactBudget, t_hit,
                "numerics.max_impacts reached at t = " + std::to_string(t_hit) + " s"});
      t = t_hit;
      break;
    }
    t = t_hit;
    if (progress.active()) {
      const int pct = static_cast<int>(100 * t / T);
      if (pct != last_pct) {
        progress.Update(t, T, std::to_string(sum.impacts) + " impacts");
        last_pct = pct;
      }
    }
  }
  progress.Update(T, T, std::to_string(sum.impacts) + " impacts");
  sample.Flight(s, t, t + 1e-300);  // a final sample exactly at T if the grid lands on it
  sum.simulated_s = t;
  FinishSummary(scene, model, zeno, second_half, first_exceedance_s, result);
  sum.wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  return result;
}

}  // namespace roughvib::sim::internal
