#include "common/parallel.h"

#include <gtest/gtest.h>

#include <optional>

#include "common/errors.h"

namespace roughvib {
namespace {

// The one thread-count rule every library uses (spectra, Welch, sweeps, ensembles, campaigns).
TEST(ThreadCount, AsGivenOtherwiseAllCores) {
  EXPECT_EQ(ThreadCount(3), 3);
  EXPECT_GE(ThreadCount(std::nullopt), 1);
  EXPECT_THROW(ThreadCount(0), Error);  // a count below 1 is bad input, not "automatic"
}

}  // namespace
}  // namespace roughvib
