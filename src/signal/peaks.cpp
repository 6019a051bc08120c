#include "signal/peaks.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "common/errors.h"

namespace roughvib::signal {
namespace {

void CheckInterval(const Interval& i, const char* name) {
  if (i.min && i.max && *i.min > *i.max) {
    throw Error(std::string(name) + ": min = " + std::to_string(*i.min) +
                " is larger than max = " + std::to_string(*i.max));
  }
}

// scipy _local_maxima_1d.
std::vector<FoundPeak> LocalMaxima(std::span<const double> x) {
  std::vector<FoundPeak> out;
  const std::size_t n = x.size();
  if (n < 3) return out;
  std::size_t i = 1;
  const std::size_t i_max = n - 1;
  while (i < i_max) {
    if (x[i - 1] < x[i]) {
      std::size_t ahead = i + 1;
      while (ahead < i_max && x[ahead] == x[i]) ++ahead;
      if (x[ahead] < x[i]) {
        FoundPeak p;
        p.left_edge = i;
        p.right_edge = ahead - 1;
        p.index = (p.left_edge + p.right_edge) / 2;
        p.plateau_size = p.right_edge - p.left_edge + 1;
        p.height = x[p.index];
        out.push_back(p);
        i = ahead;
      }
    }
    ++i;
  }
  return out;
}

}  // namespace

void FindPeaksOptions::Validate() const {
  CheckInterval(height, "height");
  CheckInterval(threshold, "threshold");
  CheckInterval(prominence, "prominence");
  CheckInterval(width, "width");
  if (distance && !(*distance >= 1.0)) {
    throw ParameterError("distance", *distance, "samples", ">= 1");
  }
  if (wlen && !(*wlen > 1.0)) throw ParameterError("wlen", *wlen, "samples", "> 1");
  if (!(rel_height >= 0.0)) throw ParameterError("rel_height", rel_height, "", ">= 0");
}

namespace {

// For every i, the position of the minimum of x over (j, i] where j is the nearest index before i
// with x[j] > x[i] (or -1): the base of a peak at i found by walking down to the left until a
// higher sample, as ComputeProminences' loop does (ties: the position nearest i). One monotonic-
// stack sweep, O(n): each stack entry carries the minimum of the stretch it covers. `step` = -1
// sweeps from the right (then ties go to the position nearest i on that side too).
std::vector<std::size_t> BasesToHigher(std::span<const double> x, int step) {
  const std::size_t n = x.size();
  std::vector<std::size_t> base(n);
  struct Entry {
    std::size_t i, min_i;
  };
  std::vector<Entry> stack;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = step > 0 ? k : n - 1 - k;
    std::size_t m = i;
    while (!stack.empty() && x[stack.back().i] <= x[i]) {
      // Strictly smaller wins; on a tie the earlier-swept position (farther from i) loses.
      if (x[stack.back().min_i] < x[m]) m = stack.back().min_i;
      stack.pop_back();
    }
    base[i] = m;
    stack.push_back({i, m});
  }
  return base;
}

}  // namespace

void ComputeProminences(std::span<const double> x, std::vector<FoundPeak>& peaks,
                        std::optional<double> wlen) {
  const std::size_t n = x.size();
  // scipy _arg_wlen_as_expected: ceil to an integer; -1 = whole sequence.
  long wl = -1;
  if (wlen && *wlen > 1.0) wl = static_cast<long>(std::ceil(*wlen));
  if (wl < 2 && !peaks.empty()) {
    // Whole sequence: the walks below cost O(n) per peak on a falling spectrum (no higher sample
    // to the right), O(n^2) in all; the stack sweeps give the same bases in O(n).
    const std::vector<std::size_t> left = BasesToHigher(x, +1), right = BasesToHigher(x, -1);
    for (FoundPeak& p : peaks) {
      p.left_base = left[p.index];
      p.right_base = right[p.index];
      p.prominence = x[p.index] - std::max(x[p.left_base], x[p.right_base]);
    }
    return;
  }
  for (FoundPeak& p : peaks) {
    const std::size_t peak = p.index;
    std::size_t i_min = 0, i_max = n - 1;
    if (wl >= 2) {
      const std::size_t half = static_cast<std::size_t>(wl / 2);
      i_min = peak >= half ? peak - half : 0;
      i_max = std::min(peak + half, n - 1);
    }
    // Left: walk down until a higher sample or the window edge; remember the minimum.
    std::size_t i = peak;
    p.left_base = peak;
    double left_min = x[peak];
    while (true) {
      if (x[i] > x[peak]) break;
      if (x[i] < left_min) {
        left_min = x[i];
        p.left_base = i;
      }
      if (i == i_min) break;
      --i;
    }
    i = peak;
    p.right_base = peak;
    double right_min = x[peak];
    while (i <= i_max && x[i] <= x[peak]) {
      if (x[i] < right_min) {
        right_min = x[i];
        p.right_base = i;
      }
      ++i;
    }
    p.prominence = x[peak] - std::max(left_min, right_min);
  }
}

void ComputeWidths(std::span<const double> x, std::vector<FoundPeak>& peaks, double rel_height) {
  for (FoundPeak& p : peaks) {
    const std::size_t peak = p.index;
    const double h = x[peak] - p.prominence * rel_height;
    p.width_height = h;
    std::size_t i = peak;
    while (p.left_base < i && h < x[i]) --i;
    double left = static_cast<double>(i);
    if (x[i] < h) left += (h - x[i]) / (x[i + 1] - x[i]);
    i = peak;
    while (i < p.right_base && h < x[i]) ++i;
    double right = static_cast<double>(i);
    if (x[i] < h) right -= (h - x[i]) / (x[i - 1] - x[i]);
    p.left_ips = left;
    p.right_ips = right;
    p.width = right - left;
  }
}

std::vector<FoundPeak> FindPeaks(std::span<const double> x, const FindPeaksOptions& options) {
  options.Validate();
  std::vector<FoundPeak> peaks = LocalMaxima(x);
  auto keep_if = [&](auto pred) {
    peaks.erase(
        std::remove_if(peaks.begin(), peaks.end(), [&](const FoundPeak& p) { return !pred(p); }),
        peaks.end());
  };
  if (options.height.active())
    keep_if([&](const FoundPeak& p) { return options.height.Contains(p.height); });
  if (options.threshold.active()) {
    keep_if([&](const FoundPeak& p) {
      const double l = x[p.index] - x[p.index - 1], r = x[p.index] - x[p.index + 1];
      return options.threshold.Contains(std::min(l, r)) &&
             options.threshold.Contains(std::max(l, r));
    });
  }
  if (options.distance && peaks.size() > 1) {
    // scipy _select_by_peak_distance: from the highest peak down, drop lower neighbours closer
    // than `distance` (ceil'd). Ties: scipy's argsort order is unspecified; we keep the later
    // one first, as a stable ascending sort iterated backwards does.
    const double dist = std::ceil(*options.distance);
    std::vector<std::size_t> order(peaks.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return peaks[a].height < peaks[b].height;
    });
    std::vector<char> keep(peaks.size(), 1);
    for (std::size_t r = peaks.size(); r-- > 0;) {
      const std::size_t j = order[r];
      if (!keep[j]) continue;
      for (std::size_t k = j; k-- > 0;) {
        if (static_cast<double>(peaks[j].index - peaks[k].index) < dist)
          keep[k] = 0;
        else
          break;
      }
      for (std::size_t k = j + 1; k < peaks.size(); ++k) {
        if (static_cast<double>(peaks[k].index - peaks[j].index) < dist)
          keep[k] = 0;
        else
          break;
      }
    }
    std::vector<FoundPeak> kept;
    for (std::size_t j = 0; j < peaks.size(); ++j)
      if (keep[j]) kept.push_back(peaks[j]);
    peaks.swap(kept);
  }
  ComputeProminences(x, peaks, options.wlen);
  if (options.prominence.active()) {
    keep_if([&](const FoundPeak& p) { return options.prominence.Contains(p.prominence); });
  }
  ComputeWidths(x, peaks, options.rel_height);
  if (options.width.active())
    keep_if([&](const FoundPeak& p) { return options.width.Contains(p.width); });
  return peaks;
}

}  // namespace roughvib::signal
