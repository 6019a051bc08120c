#include "fit/frequency_model.h"

#include <cmath>

#include <gtest/gtest.h>

#include "common/config.h"
#include "common/errors.h"
#include "fit/internal/autodiff_check.h"
#include "model/model.h"

namespace roughvib::fit {
namespace {

// The templated forms are written in SolveClosedForm's operation order, so with doubles they
// agree to a few ulps; 1e-14 relative allows ~45 ulps of reordering slack.
constexpr double kRel = 1e-14;

TEST(FrequencyModel, EqualsSolveClosedFormOnPresetsAndAGrid) {
  std::vector<model::SliderParameters> cases;
  for (const auto& n : model::PresetNames()) cases.push_back(model::Preset(n));
  for (double eps : {0.0, 0.1, 0.5, 0.9})
    for (double xi_deg : {0.5, 2.0, 10.0, 30.0})
      for (double kr : {0.0, 0.1, 0.25}) {
        auto p = model::Preset("paper-experiment");
        p.eps = eps;
        p.xi_rad = model::DegToRad(xi_deg);
        p.kr = kr;
        p.load_N = 0.3 + eps;
        p.speed_m_s = 5 + xi_deg;
        cases.push_back(p);
      }
  int compared = 0;
  for (const auto& p : cases) {
    const auto r = model::SolveClosedForm(p);
    auto f = [&](ModelKind m) {
      return Frequency<double>(m, p.load_N, p.speed_m_s, p.mass_kg, p.kl, p.kr, p.eps, p.xi_rad,
                               1.0);
    };
    auto fk = [&](ModelKind m) {
      return FrequencyFromKappa<double>(m, p.load_N, p.speed_m_s, p.mass_kg, p.kl, p.kr,
                                        KappaT(p.eps, p.xi_rad), 1.0);
    };
    ASSERT_TRUE(r.f_b_Hz.has_value());
    EXPECT_NEAR(f(ModelKind::kEq8), *r.f_b_Hz, kRel * *r.f_b_Hz);
    EXPECT_NEAR(fk(ModelKind::kEq8), *r.f_b_Hz, kRel * *r.f_b_Hz);
    if (r.f_c_Hz) {
      EXPECT_NEAR(f(ModelKind::kEq28), *r.f_c_Hz, kRel * *r.f_c_Hz);
      EXPECT_NEAR(f(ModelKind::kEq40), *r.f_m_Hz, kRel * *r.f_m_Hz);
      EXPECT_NEAR(fk(ModelKind::kEq40), *r.f_m_Hz, kRel * *r.f_m_Hz);
      ++compared;
    }
  }
  EXPECT_GT(compared, 30);  // the rest are large-rocking cases without f_c
}

TEST(FrequencyModel, PaperSection6Gives141_77Hz) {
  const auto p = model::Preset("paper-experiment");
  const double f = Frequency<double>(ModelKind::kEq40, p.load_N, p.speed_m_s, p.mass_kg, p.kl, p.kr,
                                     p.eps, p.xi_rad, 1.0);
  EXPECT_NEAR(f, 141.77, 0.005);  // physics notes: 141.77 Hz (paper: 142 Hz)
}

// Ceres' Jets carry the derivative the fits use; compare with the analytic one of Eq. (40):
// d f / d xi = -f / (sin xi cos xi).
TEST(FrequencyModel, JetDerivativeMatchesAnalytic) {
  const auto p = model::Preset("paper-experiment");
  const double f = Frequency<double>(ModelKind::kEq40, p.load_N, p.speed_m_s, p.mass_kg, p.kl, p.kr,
                                     p.eps, p.xi_rad, 1.0);
  const double jet = internal::JetFrequencyDerivativeXi(ModelKind::kEq40, p.load_N, p.speed_m_s,
                                                        p.mass_kg, p.kl, p.kr, p.eps, p.xi_rad);
  const double analytic = -f / (std::sin(p.xi_rad) * std::cos(p.xi_rad));
  EXPECT_NEAR(jet, analytic, 1e-12 * std::abs(analytic));
}

}  // namespace
}  // namespace roughvib::fit
