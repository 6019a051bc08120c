// Section 4.4's rough scenes: the slider's contact shape and the periodic counter surface as
// profiles (generated from the scene seed or read from files), and the energy each slider point
// dissipates, which drives Eq. (39)'s wear.
//
// Energy per contact point (W_i of Eq. (39)). In an impact the body's generalised velocity jumps
// by M^-1 W Lambda. Within one phase (compression S -> C, expansion C -> E) the LCP applies the
// phase's impulses together, so along the phase the relative velocities g_dot = W^T q_dot + w_hat
// vary linearly with the impulse; the work of contact i over the phase is therefore exactly
// Lambda_i . (g_dot_start,i + g_dot_end,i) / 2 (normal and tangential parts). Summing over the
// contacts, sum_i Lambda_i . (g_dot_a + g_dot_b)/2 = (q_dot_b - q_dot_a)^T M (q_dot_a + q_dot_b)/2
// + Lambda^T w_hat = Delta T - W_surface, with W_surface = -Lambda^T w_hat the work the moving
// counter surface does on the body. So
//   W_i = -sum_phases Lambda_i . (g_dot_start,i + g_dot_end,i) / 2  >= 0 (per phase, per contact)
// and sum_i W_i = W_surface - Delta T: the mechanical energy lost in the impact. On a fixed
// surface (w_hat = 0) it is the loss of kinetic energy, T_before - T_after (tests/sim).
#pragma once
#include <memory>

#include "sim/profile.h"
#include "sim/scene.h"

namespace roughvib::sim {

struct RoughProfiles {
  std::shared_ptr<const Profile> slider, counter;
};

// The profiles a rough scene runs on: scene.slider_profile / counter_profile when set, else
// generated from scene.seed (slider DeriveSeed(seed, 0, 0), counter DeriveSeed(seed, 0, 1)) or
// read from the files. Throws ConfigError / roughvib::Error for a slider longer than the counter
// surface or a file that cannot be read (io::ReadProfile's messages name file, row and value).
RoughProfiles RealiseProfiles(const Scene& scene);

// Generates a profile from a spec (not file) with the given seed.
Profile GenerateFromSpec(const ProfileSpec& spec, std::uint64_t seed);

}  // namespace roughvib::sim
