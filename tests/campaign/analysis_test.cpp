#include "campaign/analysis.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_results.h"

namespace roughvib::campaign {
namespace {

using fixtures::ConvergedFit;
using ::testing::HasSubstr;

// A campaign result holding a closed-form fit with p-value `p_closed` and a simulator-corrected
// fit with `p_corrected` (std::nullopt: that fit was not made).
CampaignResult WithFits(std::optional<double> p_closed, std::optional<double> p_corrected) {
  CampaignResult r;
  if (p_closed) r.fit = ConvergedFit(*p_closed);
  if (p_corrected) r.fit_corrected = ConvergedFit(*p_corrected);
  return r;
}

// The rule (kLeadingFitRule): a fit passes with p >= kFitPassP; the corrected fit leads when it
// passes, else the closed form when it passes, else the larger p, said to fail.
TEST(LeadingFit, CorrectedFitLeadsWhenItPasses) {
  const CampaignResult r = WithFits(0.2, 0.5);
  const LeadingFit L = ChooseLeadingFit(r);
  EXPECT_EQ(L.fit, &*r.fit_corrected);
  EXPECT_EQ(L.which, FitKind::kSimCorrected);
  EXPECT_TRUE(L.passes);
  EXPECT_EQ(L.other, &*r.fit);
  EXPECT_EQ(L.other_which, FitKind::kClosedForm);
  EXPECT_TRUE(L.other_passes);
  EXPECT_EQ(L.why,
            "it passes its goodness-of-fit test (p = 0.5) and removes the closed form's departure "
            "from the simulated bounce");
  EXPECT_EQ(L.why_not,
            "it passes too (p = 0.2), but Eq. (40) alone is biased against the simulated bounce");
}

TEST(LeadingFit, ClosedFormLeadsWhenOnlyItPasses) {
  const CampaignResult r = WithFits(0.2, 0.001);
  const LeadingFit L = ChooseLeadingFit(r);
  EXPECT_EQ(L.which, FitKind::kClosedForm);
  EXPECT_TRUE(L.passes);
  EXPECT_FALSE(L.other_passes);
  EXPECT_THAT(L.why_not, HasSubstr("it fails its goodness-of-fit test (p = 0.001): it does not "
                                   "fit, so it is no correction of the closed-form fit"));
}

TEST(LeadingFit, NeitherPassesTheCloserLeadsMarkedFailing) {
  const LeadingFit L = ChooseLeadingFit(WithFits(0.002, 0.005));
  EXPECT_EQ(L.which, FitKind::kSimCorrected);
  EXPECT_FALSE(L.passes);
  EXPECT_THAT(L.why, HasSubstr("no fit passes its goodness-of-fit test; this one comes closest"));
  EXPECT_THAT(L.why_not, HasSubstr("it fails its goodness-of-fit test too (p = 0.002)"));
  // The threshold itself passes.
  EXPECT_TRUE(ChooseLeadingFit(WithFits(kFitPassP, std::nullopt)).passes);
}

TEST(LeadingFit, OnlyConvergedFitsCount) {
  EXPECT_EQ(ChooseLeadingFit(CampaignResult{}).fit, nullptr);
  CampaignResult r = WithFits(0.5, 0.5);
  r.fit_corrected->status = fit::FitResult::Status::kFailed;
  const LeadingFit L = ChooseLeadingFit(r);
  EXPECT_EQ(L.which, FitKind::kClosedForm);
  EXPECT_EQ(L.other, nullptr);
  // Without a p-value (no degrees of freedom) a fit does not pass.
  EXPECT_FALSE(ChooseLeadingFit(WithFits(std::nullopt, std::nullopt)).fit);
  r = CampaignResult{};
  r.fit = ConvergedFit(std::nullopt);
  EXPECT_FALSE(ChooseLeadingFit(r).passes);
  EXPECT_THAT(ChooseLeadingFit(r).why, HasSubstr("no p-value (no degrees of freedom)"));
}

// f = C' F / v_s with C' = C / m: the pinned number divided by the mass, interval and all.
TEST(LawOf, PinnedNumberOverTheMass) {
  const auto law = LawOf(ConvergedFit(0.5), 0.002);
  ASSERT_TRUE(law);
  EXPECT_DOUBLE_EQ(law->c, 0.2);
  EXPECT_DOUBLE_EQ(law->c_prime, 100);
  EXPECT_DOUBLE_EQ(law->c_prime_lo, 95);
  EXPECT_DOUBLE_EQ(law->c_prime_hi, 105);
  EXPECT_FALSE(LawOf(ConvergedFit(0.5), std::nullopt));
  EXPECT_FALSE(LawOf(ConvergedFit(0.5, false), 0.002));  // nothing pinned
}

}  // namespace
}  // namespace roughvib::campaign
