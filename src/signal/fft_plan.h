// Real-to-complex FFTs through FFTW3 with plans made once per (size, placement, threads) and
// reused: a process-wide, thread-safe plan cache. FFTW's planner is not thread-safe, so every
// planner call (and fftw_plan_with_nthreads) runs under one mutex; executing a plan on new
// arrays (fftw_execute_dft_r2c) is thread-safe and needs no lock.
#pragma once
#include <complex>
#include <cstddef>
#include <memory>
#include <span>
#include <string>

namespace roughvib::signal {

// An fftw_malloc'd array (SIMD-aligned, as the cached plans require). Move-only.
template <typename T>
class AlignedBuffer {
 public:
  AlignedBuffer() = default;
  explicit AlignedBuffer(std::size_t n);
  ~AlignedBuffer();
  AlignedBuffer(AlignedBuffer&& o) noexcept : data_(o.data_), size_(o.size_) {
    o.data_ = nullptr;
    o.size_ = 0;
  }
  AlignedBuffer& operator=(AlignedBuffer&& o) noexcept;
  AlignedBuffer(const AlignedBuffer&) = delete;
  AlignedBuffer& operator=(const AlignedBuffer&) = delete;
  T* data() { return data_; }
  const T* data() const { return data_; }
  std::size_t size() const { return size_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  std::span<T> span() { return {data_, size_}; }

 private:
  T* data_ = nullptr;
  std::size_t size_ = 0;
};

enum class FftPlacement {
  kOutOfPlace,  // input n doubles, output n/2+1 complex, separate arrays
  kInPlace,     // one array of 2 (n/2+1) doubles: the first n hold the input, then the output
};

// A cached r2c plan of length n. Execute() takes fftw_malloc'd arrays (AlignedBuffer); the
// input is preserved for kOutOfPlace and overwritten for kInPlace.
class RealFftPlan {
 public:
  std::size_t size() const { return n_; }
  FftPlacement placement() const { return placement_; }
  int threads() const { return threads_; }
  // Out-of-place: in has n doubles, out n/2+1 complex.
  void Execute(const double* in, std::complex<double>* out) const;
  // In-place: data has 2 (n/2+1) doubles.
  void ExecuteInPlace(double* data) const;
  ~RealFftPlan();
  RealFftPlan(const RealFftPlan&) = delete;
  RealFftPlan& operator=(const RealFftPlan&) = delete;

 private:
  friend class FftPlanCache;
  RealFftPlan() = default;
  void* plan_ = nullptr;  // fftw_plan
  std::size_t n_ = 0;
  FftPlacement placement_ = FftPlacement::kOutOfPlace;
  int threads_ = 1;
};

// How hard the planner works. kMeasure (FFTW_MEASURE) times candidate algorithms: worth it for
// a size used many times (Welch segments, spectrogram frames), and only applied up to
// n = 65536; kEstimate (FFTW_ESTIMATE) plans from heuristics in microseconds (one-off
// transforms of a whole record).
enum class FftRigor { kEstimate, kMeasure };

// The process-wide plan cache. Get() plans on first use of a (n, placement, threads, rigor) key
// and returns the same plan afterwards. Plans live until Clear() or process exit.
class FftPlanCache {
 public:
  static FftPlanCache& Instance();
  // threads >= 1: FFTW's own threads inside one transform (fftw3_threads), used for long
  // records; Welch parallelises over segments instead and asks for threads = 1.
  std::shared_ptr<const RealFftPlan> Get(std::size_t n, FftPlacement placement, int threads = 1,
                                         FftRigor rigor = FftRigor::kEstimate);
  std::size_t size() const;           // number of cached plans
  std::size_t plans_created() const;  // total planner calls so far (tests check reuse)
  void Clear();

  // FFTW wisdom: plans remembered between processes. Creating FFTW's planner and its first
  // plan costs 6-12 ms on this 2-core VM whatever n (64 points: 8.5 ms; 20,000: 11 ms), mostly
  // first touches of the library's codelet pages; from wisdom the same plan costs 3 ms. The
  // plan from ESTIMATE wisdom is the one ESTIMATE makes (the same bits out).
  // SetWisdom() keeps `wisdom` (FFTW's text format) to import before the first planner call,
  // so a process that plans nothing pays nothing; text FFTW does not accept (another version,
  // damaged) is dropped and planning goes on as without. ExportWisdom() gives everything the
  // planner knows (empty when nothing was planned), to store for the next process.
  void SetWisdom(std::string wisdom);
  std::string ExportWisdom() const;
  // Whether FFTW accepted the last imported wisdom (false before any import).
  bool wisdom_accepted() const;

 private:
  FftPlanCache();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace roughvib::signal
