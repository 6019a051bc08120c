#include "signal/welch.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <thread>

#include <unsupported/Eigen/SpecialFunctions>

#include "common/errors.h"
#include "common/parallel.h"
#include "signal/fft_plan.h"
#include "signal/internal/checks.h"

namespace roughvib::signal {
namespace {

// Per-thread scratch: one segment in, its transform out.
struct SegmentWorker {
  AlignedBuffer<double> in;
  AlignedBuffer<std::complex<double>> out;
  std::vector<double> sums;  // sum over this worker's segments of |X_k|^2
  SegmentWorker(std::size_t nfft, std::size_t nbins) : in(nfft), out(nbins), sums(nbins, 0.0) {
    for (std::size_t k = 0; k < nfft; ++k) in[k] = 0.0;
  }
};

void ProcessSegment(const double* seg, std::size_t len, const std::vector<double>& w,
                    Detrend detrend, const RealFftPlan& plan, SegmentWorker& wk) {
  double* in = wk.in.data();
  std::copy(seg, seg + len, in);
  RemoveTrend(std::span<double>(in, len), detrend);
  for (std::size_t k = 0; k < len; ++k) in[k] *= w[k];
  // in[len..nfft) stays zero (set once in the constructor).
  plan.Execute(in, wk.out.data());
  const std::complex<double>* X = wk.out.data();
  double* s = wk.sums.data();
  const std::size_t nb = wk.sums.size();
  for (std::size_t k = 0; k < nb; ++k) s[k] += std::norm(X[k]);
}

// Quantile of the chi-square law with nu degrees of freedom: solves P(nu/2, x/2) = q for x, with
// P Eigen's regularised lower incomplete gamma; bracketing, then bisection to 1e-15 relative
// (60-odd CDF evaluations: cheap next to a PSD). Checked against scipy.stats.chi2.ppf.
double ChiSquareQuantile(double nu, double q) {
  auto cdf = [&](double x) { return Eigen::numext::igamma(0.5 * nu, 0.5 * x); };
  double lo = 0.0, hi = std::max(1.0, nu);
  while (cdf(hi) < q) hi *= 2.0;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (cdf(mid) < q)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

void WelchOptions::Validate() const {
  if (segment_length < 4) {
    throw ParameterError("segment_length", static_cast<double>(segment_length), "samples", ">= 4");
  }
  const std::size_t ov = overlap_samples();
  if (ov >= segment_length) {
    throw Error("overlap = " + std::to_string(ov) +
                " samples must be smaller than segment_length = " + std::to_string(segment_length) +
                " samples");
  }
  if (nfft && *nfft < segment_length) {
    throw Error("nfft = " + std::to_string(*nfft) + " is shorter than segment_length = " +
                std::to_string(segment_length) + "; expected nfft >= segment_length (or no nfft)");
  }
  if (confidence_level && !(*confidence_level > 0.0 && *confidence_level < 1.0)) {
    throw ParameterError("confidence_level", *confidence_level, "", "0 < confidence_level < 1");
  }
  if (threads && *threads < 1)
    throw ParameterError("threads", *threads, "", ">= 1 (absent: all cores)");
}

std::string ScalingName(PsdScaling s) { return s == PsdScaling::kDensity ? "density" : "spectrum"; }

double WelchDof(const std::vector<double>& w, std::size_t step, std::size_t segments,
                ConfidenceDof rule) {
  const double K = static_cast<double>(segments);
  if (rule == ConfidenceDof::kSegments || segments < 2) return 2.0 * K;
  double s2 = 0.0;
  for (double v : w) s2 += v * v;
  double denom = 1.0;
  for (std::size_t m = 1; m < segments; ++m) {
    const std::size_t shift = m * step;
    if (shift >= w.size()) break;
    double c = 0.0;
    for (std::size_t n = 0; n + shift < w.size(); ++n) c += w[n] * w[n + shift];
    const double rho = c / s2;
    denom += 2.0 * (1.0 - static_cast<double>(m) / K) * rho * rho;
  }
  return 2.0 * K / denom;
}

struct WelchAccumulator::Impl {
  double fs = 0.0;
  WelchOptions opt;
  std::size_t L = 0, step = 0, nfft = 0, nbins = 0;
  std::vector<double> w;
  WindowProperties props;
  std::shared_ptr<const RealFftPlan> plan;
  std::vector<double> sums;
  std::size_t segments = 0;
  std::size_t total = 0;       // samples seen
  std::size_t next_start = 0;  // global index of the next segment's first sample
  std::vector<double> carry;   // samples [carry_start, total) still needed
  std::size_t carry_start = 0;
  bool have_first = false, varies = false;
  double first = 0.0;
  int threads = 1;

  // Processes segments wholly inside `chunk` (global offset `base`) starting at `starts`.
  void ProcessDirect(const double* chunk, std::size_t base,
                     const std::vector<std::size_t>& starts) {
    if (starts.empty()) return;
    const int T = starts.size() >= opt.threaded_min_segments
                      ? std::min<int>(threads, static_cast<int>(starts.size()))
                      : 1;
    std::vector<SegmentWorker> workers;
    workers.reserve(T);
    for (int t = 0; t < T; ++t) workers.emplace_back(nfft, nbins);
    auto run = [&](int t) {
      const std::size_t lo = starts.size() * t / T, hi = starts.size() * (t + 1) / T;
      for (std::size_t i = lo; i < hi; ++i) {
        ProcessSegment(chunk + (starts[i] - base), L, w, opt.detrend, *plan, workers[t]);
      }
    };
    if (T == 1) {
      run(0);
    } else {
      std::vector<std::thread> pool;
      for (int t = 1; t < T; ++t) pool.emplace_back(run, t);
      run(0);
      for (auto& th : pool) th.join();
    }
    for (int t = 0; t < T; ++t) {
      for (std::size_t k = 0; k < nbins; ++k) sums[k] += workers[t].sums[k];
    }
    segments += starts.size();
  }
};

WelchAccumulator::WelchAccumulator(double sample_rate_Hz, WelchOptions options)
    : impl_(std::make_unique<Impl>()) {
  options.Validate();
  internal::CheckSampleRate(sample_rate_Hz);
  Impl& s = *impl_;
  s.fs = sample_rate_Hz;
  s.opt = options;
  s.L = options.segment_length;
  s.step = s.L - options.overlap_samples();
  s.nfft = options.nfft.value_or(s.L);
  s.nbins = s.nfft / 2 + 1;
  s.w = MakeWindow(options.window, s.L);
  s.props = ComputeWindowProperties(options.window, s.w);
  s.plan = FftPlanCache::Instance().Get(s.nfft, FftPlacement::kOutOfPlace, 1, FftRigor::kMeasure);
  s.sums.assign(s.nbins, 0.0);
  s.threads = ThreadCount(options.threads);
}

WelchAccumulator::~WelchAccumulator() = default;
WelchAccumulator::WelchAccumulator(WelchAccumulator&&) noexcept = default;
WelchAccumulator& WelchAccumulator::operator=(WelchAccumulator&&) noexcept = default;

void WelchAccumulator::Add(std::span<const double> chunk) {
  Impl& s = *impl_;
  if (chunk.empty()) return;
  internal::CheckFinite(chunk, "record", s.total);
  if (!s.have_first) {
    s.first = chunk[0];
    s.have_first = true;
  }
  if (!s.varies) {
    for (double v : chunk) {
      if (v != s.first) {
        s.varies = true;
        break;
      }
    }
  }
  const std::size_t base = s.total;
  const std::size_t end = base + chunk.size();
  std::vector<std::size_t> direct;
  SegmentWorker* straddle_worker = nullptr;
  std::unique_ptr<SegmentWorker> owned;
  std::vector<double> seg;
  while (s.next_start + s.L <= end) {
    if (s.next_start >= base) {
      direct.push_back(s.next_start);
    } else {
      // Straddles the carry and this chunk: assemble it.
      seg.resize(s.L);
      const std::size_t from_carry = base - s.next_start;
      std::copy_n(s.carry.begin() + static_cast<std::ptrdiff_t>(s.next_start - s.carry_start),
                  from_carry, seg.begin());
      std::copy_n(chunk.begin(), s.L - from_carry,
                  seg.begin() + static_cast<std::ptrdiff_t>(from_carry));
      if (!straddle_worker) {
        owned = std::make_unique<SegmentWorker>(s.nfft, s.nbins);
        straddle_worker = owned.get();
      }
      ProcessSegment(seg.data(), s.L, s.w, s.opt.detrend, *s.plan, *straddle_worker);
      ++s.segments;
    }
    s.next_start += s.step;
  }
  if (straddle_worker) {
    for (std::size_t k = 0; k < s.nbins; ++k) s.sums[k] += straddle_worker->sums[k];
  }
  s.ProcessDirect(chunk.data(), base, direct);
  // Keep what later segments need: [next_start, end).
  std::vector<double> keep;
  if (s.next_start < end) {
    keep.reserve(end - s.next_start);
    for (std::size_t g = s.next_start; g < end; ++g) {
      keep.push_back(g >= base ? chunk[g - base] : s.carry[g - s.carry_start]);
    }
  }
  s.carry.swap(keep);
  s.carry_start = s.next_start;
  s.total = end;
}

std::size_t WelchAccumulator::samples() const { return impl_->total; }
std::size_t WelchAccumulator::segments() const { return impl_->segments; }

WelchResult WelchAccumulator::Result() const {
  const Impl& s = *impl_;
  if (s.total == 0) {
    throw Error("record is empty (0 samples); expected at least segment_length = " +
                std::to_string(s.L) + " samples");
  }
  if (s.segments == 0) {
    throw Error("segment_length = " + std::to_string(s.L) + " samples is longer than the record (" +
                std::to_string(s.total) + " samples); expected segment_length <= record length");
  }
  if (!s.varies) {
    throw Error("record is constant (every one of its " + std::to_string(s.total) +
                " samples = " + std::to_string(s.first) + "); its PSD is zero except at 0 Hz");
  }
  WelchResult r;
  r.segments = s.segments;
  r.samples = s.total;
  r.samples_used = (s.segments - 1) * s.step + s.L;
  r.segment_length = s.L;
  r.overlap = s.L - s.step;
  r.nfft = s.nfft;
  r.sample_rate_Hz = s.fs;
  r.window = s.props;
  r.enbw_bins = s.props.enbw_bins;
  r.enbw_Hz = s.props.enbw_bins * s.fs / static_cast<double>(s.L);
  r.scaling = s.opt.scaling;
  r.quantity = s.opt.quantity;
  const double scale = s.opt.scaling == PsdScaling::kDensity ? 1.0 / (s.fs * s.props.sum_squares)
                                                             : 1.0 / (s.props.sum * s.props.sum);
  const double K = static_cast<double>(s.segments);
  r.frequency_Hz.resize(s.nbins);
  r.psd.resize(s.nbins);
  const double df = s.fs / static_cast<double>(s.nfft);
  const double two_pi = 2.0 * std::numbers::pi;
  for (std::size_t k = 0; k < s.nbins; ++k) {
    const bool single = k == 0 || (s.nfft % 2 == 0 && k == s.nfft / 2);
    // scipy: mean over segments of (|X|^2 scale), then the one-sided doubling.
    double p = s.sums[k] * scale / K;
    if (!single) p *= 2.0;
    const double f = static_cast<double>(k) * df;
    if (s.opt.quantity == SpectrumQuantity::kVelocityFromDisplacement)
      p *= (two_pi * f) * (two_pi * f);
    r.frequency_Hz[k] = f;
    r.psd[k] = p;
  }
  if (s.opt.confidence_level) {
    const double p = *s.opt.confidence_level;
    r.confidence_level = p;
    r.dof = WelchDof(s.w, s.step, s.segments, s.opt.confidence_dof);
    // MATLAB pwelch: [P nu / chi2inv((1+p)/2, nu), P nu / chi2inv((1-p)/2, nu)].
    const double lo_fac = r.dof / ChiSquareQuantile(r.dof, 0.5 * (1.0 + p));
    const double hi_fac = r.dof / ChiSquareQuantile(r.dof, 0.5 * (1.0 - p));
    r.lower.resize(s.nbins);
    r.upper.resize(s.nbins);
    for (std::size_t k = 0; k < s.nbins; ++k) {
      r.lower[k] = r.psd[k] * lo_fac;
      r.upper[k] = r.psd[k] * hi_fac;
    }
  }
  return r;
}

WelchResult ComputeWelch(std::span<const double> x, double sample_rate_Hz,
                         const WelchOptions& options) {
  if (x.empty()) {
    throw Error("record is empty (0 samples); expected at least segment_length = " +
                std::to_string(options.segment_length) + " samples");
  }
  if (x.size() < options.segment_length) {
    throw Error("segment_length = " + std::to_string(options.segment_length) +
                " samples is longer than the record (" + std::to_string(x.size()) +
                " samples); expected segment_length <= record length");
  }
  WelchAccumulator acc(sample_rate_Hz, options);
  acc.Add(x);
  return acc.Result();
}

}  // namespace roughvib::signal
