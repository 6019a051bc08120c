#include "signal/internal/dtft.h"

#include <algorithm>
#include <cmath>

namespace roughvib::signal::internal {
namespace {

constexpr std::size_t kLanes = 4;
constexpr std::size_t kSeedEvery = 1024;  // a multiple of kLanes

template <bool kWindowed, bool kDerivatives>
DtftSums SumsImpl(std::span<const double> x, std::span<const double> w, double omega, double c) {
  const std::size_t n = x.size();
  // Lane j holds e^{-j omega t} for the samples k = j (mod 4) of the current block.
  const double rc = std::cos(omega * static_cast<double>(kLanes)),
               rs = -std::sin(omega * static_cast<double>(kLanes));
  double s0r[kLanes] = {}, s0i[kLanes] = {}, s1r[kLanes] = {}, s1i[kLanes] = {}, s2r[kLanes] = {},
         s2i[kLanes] = {};
  double pr[kLanes], pi[kLanes];
  for (std::size_t b = 0; b < n; b += kSeedEvery) {
    const std::size_t e = std::min(n, b + kSeedEvery);
    for (std::size_t j = 0; j < kLanes; ++j) {
      const double a = -omega * (static_cast<double>(b + j) - c);
      pr[j] = std::cos(a);
      pi[j] = std::sin(a);
    }
    auto add = [&](std::size_t j, std::size_t k) {
      const double v = kWindowed ? x[k] * w[k] : x[k];
      const double zr = v * pr[j], zi = v * pi[j];
      s0r[j] += zr;
      s0i[j] += zi;
      if constexpr (kDerivatives) {
        const double t = static_cast<double>(k) - c;
        s1r[j] += t * zr;
        s1i[j] += t * zi;
        s2r[j] += (t * t) * zr;
        s2i[j] += (t * t) * zi;
      }
      const double nr = pr[j] * rc - pi[j] * rs;
      pi[j] = pr[j] * rs + pi[j] * rc;
      pr[j] = nr;
    };
    std::size_t k = b;
    for (; k + kLanes <= e; k += kLanes) {
      for (std::size_t j = 0; j < kLanes; ++j) add(j, k + j);
    }
    for (std::size_t j = 0; k + j < e; ++j) add(j, k + j);  // the record's last few samples
  }
  DtftSums s;
  for (std::size_t j = 0; j < kLanes; ++j) {
    s.y0 += std::complex<double>(s0r[j], s0i[j]);
    s.y1 += std::complex<double>(s1r[j], s1i[j]);
    s.y2 += std::complex<double>(s2r[j], s2i[j]);
  }
  return s;
}

}  // namespace

DtftSums Sums(std::span<const double> x, std::span<const double> w, double omega, double c,
              bool derivatives) {
  if (w.empty())
    return derivatives ? SumsImpl<false, true>(x, w, omega, c)
                       : SumsImpl<false, false>(x, w, omega, c);
  return derivatives ? SumsImpl<true, true>(x, w, omega, c) : SumsImpl<true, false>(x, w, omega, c);
}

}  // namespace roughvib::signal::internal
