// Free flight between impacts (Section 4, Eqs. (29), (30)): M qddot = (-F, 0), so x is quadratic
// in time and phi linear. Closed form (exact) or the paper's RK4, which is exact for this
// right-hand side up to rounding: its cost shows in run time, not in accuracy.
#pragma once
#include <cmath>

namespace roughvib::sim::internal {

// Generalised coordinates and velocities of the body: x [m] (vertical, up), phi [rad], and
// their rates. A point body keeps phi = phidot = 0.
struct State {
  double x = 0, phi = 0, xd = 0, phid = 0;
};

class Flight {
 public:
  // g_m_s2 = F / m; rk4_step_s > 0 selects RK4 with steps of at most that length.
  Flight(double g_m_s2, bool rk4, double rk4_step_s) : g_(g_m_s2), rk4_(rk4), h_(rk4_step_s) {}

  double g() const { return g_; }

  // The state after flying `tau` seconds from s0.
  State operator()(const State& s0, double tau) const {
    return rk4_ ? Rk4(s0, tau) : Exact(s0, tau);
  }

 private:
  State Exact(const State& s0, double tau) const {
    State s = s0;
    s.x = s0.x + s0.xd * tau - 0.5 * g_ * tau * tau;
    s.xd = s0.xd - g_ * tau;
    s.phi = s0.phi + s0.phid * tau;
    return s;
  }
  // Steps are taken on the grid k h from the flight start; the last grid state is cached, so a
  // sequence of increasing queries costs one step each (the event searches query in order).
  State Rk4(const State& s0, double tau) const {
    const bool same_flight = cache_.valid && cache_.s0.x == s0.x && cache_.s0.xd == s0.xd &&
                             cache_.s0.phi == s0.phi && cache_.s0.phid == s0.phid;
    const long k_target = static_cast<long>(std::floor(tau / h_));
    if (!same_flight || cache_.k > k_target) cache_ = {true, s0, 0, s0};
    while (cache_.k < k_target) {
      cache_.s = Rk4Step(cache_.s, h_);
      ++cache_.k;
    }
    const double rest = tau - static_cast<double>(cache_.k) * h_;
    return rest > 0 ? Rk4Step(cache_.s, rest) : cache_.s;
  }
  State Rk4Step(State s, double dt) const {
    // y' = (xd, phid, -g, 0); stages written out.
    const double k1x = s.xd, k1xd = -g_;
    const double k2x = s.xd + 0.5 * dt * k1xd, k2xd = -g_;
    const double k3x = s.xd + 0.5 * dt * k2xd, k3xd = -g_;
    const double k4x = s.xd + dt * k3xd, k4xd = -g_;
    s.x += dt / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    s.xd += dt / 6 * (k1xd + 2 * k2xd + 2 * k3xd + k4xd);
    s.phi += dt * s.phid;
    return s;
  }
  struct Rk4Cache {
    bool valid = false;
    State s0;
    long k = 0;
    State s;
  };

  double g_;
  bool rk4_;
  double h_;
  mutable Rk4Cache cache_;
};

}  // namespace roughvib::sim::internal
