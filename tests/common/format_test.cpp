// The one number formatter (common/format.h) and the one JSON-or-null rule
// (common/json_optional.h), against printf and std::to_chars as references.
#include "common/format.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "common/json_optional.h"

namespace roughvib {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Printf(const char* fmt, int n, double v) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, n, v);
  return buf;
}

const double kValues[] = {0.0, -0.0, 1.0, 1234.5678, -0.000012345, 6.02e23, 1e-300, 0.1, 2.0 / 3.0};

TEST(FormatNumber, IsPrintfG) {
  for (double v : kValues)
    for (int significant : {1, 2, 4, 6, 10, 17})
      EXPECT_EQ(FormatNumber(v, significant), Printf("%.*g", significant, v)) << v;
  EXPECT_EQ(FormatNumber(1234.5678, 4), "1235");
  EXPECT_EQ(FormatNumber(0.000012345, 3), "1.23e-05");
}

TEST(FormatNumber, NonFiniteNeverReadsMinusNan) {
  EXPECT_EQ(FormatNumber(kNaN), "nan");
  EXPECT_EQ(FormatNumber(-kNaN), "nan");
  EXPECT_EQ(FormatNumber(kInf), "inf");
  EXPECT_EQ(FormatNumber(-kInf), "-inf");
  EXPECT_EQ(FormatFixed(-kNaN, 2), "nan");
}

TEST(FormatNumber, NotFiniteTextAndEmptyOptional) {
  EXPECT_EQ(FormatNumber(kNaN, 4, "n/a"), "n/a");
  EXPECT_EQ(FormatNumber(-kInf, 4, "-"), "-");
  EXPECT_EQ(FormatNumber(2.5, 4, "-"), "2.5");
  EXPECT_EQ(FormatNumber(std::optional<double>(), 4), "-");
  EXPECT_EQ(FormatNumber(std::optional<double>(0.125), 2), "0.12");
}

TEST(FormatFixed, IsPrintfF) {
  for (double v : kValues)
    for (int decimals : {0, 1, 3, 12})
      EXPECT_EQ(FormatFixed(v, decimals), Printf("%.*f", decimals, v)) << v;
  EXPECT_EQ(FormatFixed(1e308, 12).size(), 309u + 1 + 12);  // the widest: no truncation
}

TEST(FormatExactAndShortest, ReadBackAsTheSameDouble) {
  for (double v : kValues) {
    EXPECT_EQ(std::stod(FormatExact(v)), v);
    EXPECT_EQ(std::stod(FormatShortest(v)), v);
  }
  EXPECT_EQ(FormatExact(0.1), "0.10000000000000001");
  EXPECT_EQ(FormatShortest(0.1), "0.1");
  EXPECT_EQ(FormatShortest(5e-6), "5e-06");
}

TEST(JsonOrNull, NullForMissingOrNotFinite) {
  EXPECT_TRUE(JsonOrNull(std::optional<double>()).is_null());
  EXPECT_TRUE(JsonOrNull(kNaN).is_null());
  EXPECT_TRUE(JsonOrNull(std::optional<double>(kInf)).is_null());
  EXPECT_EQ(JsonOrNull(std::optional<double>(2.5)).get<double>(), 2.5);
  EXPECT_EQ(JsonOrNull(-0.5).get<double>(), -0.5);
  const nlohmann::json j = {{"a", 1.5}, {"b", nullptr}};
  EXPECT_EQ(OptionalNumber(j, "a"), 1.5);
  EXPECT_FALSE(OptionalNumber(j, "b"));
  EXPECT_FALSE(OptionalNumber(j, "c"));
}

}  // namespace
}  // namespace roughvib
