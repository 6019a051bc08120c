#include "signal/fft_plan.h"

#include <fftw3.h>

#include <map>
#include <mutex>
#include <new>
#include <string>
#include <tuple>

namespace roughvib::signal {

template <typename T>
AlignedBuffer<T>::AlignedBuffer(std::size_t n) : size_(n) {
  if (n > 0) {
    data_ = static_cast<T*>(fftw_malloc(n * sizeof(T)));
    if (!data_) throw std::bad_alloc();
  }
}
template <typename T>
AlignedBuffer<T>::~AlignedBuffer() {
  if (data_) fftw_free(data_);
}
template <typename T>
AlignedBuffer<T>& AlignedBuffer<T>::operator=(AlignedBuffer&& o) noexcept {
  if (this != &o) {
    if (data_) fftw_free(data_);
    data_ = o.data_;
    size_ = o.size_;
    o.data_ = nullptr;
    o.size_ = 0;
  }
  return *this;
}
template class AlignedBuffer<double>;
template class AlignedBuffer<std::complex<double>>;

void RealFftPlan::Execute(const double* in, std::complex<double>* out) const {
  // FFTW's new-array execute does not modify `in` for out-of-place r2c (FFTW_PRESERVE_INPUT is
  // the default there), hence the const_cast.
  fftw_execute_dft_r2c(static_cast<fftw_plan>(plan_), const_cast<double*>(in),
                       reinterpret_cast<fftw_complex*>(out));
}

void RealFftPlan::ExecuteInPlace(double* data) const {
  fftw_execute_dft_r2c(static_cast<fftw_plan>(plan_), data, reinterpret_cast<fftw_complex*>(data));
}

RealFftPlan::~RealFftPlan() {
  // fftw_destroy_plan is a planner call: serialised by the cache, which owns every plan.
  if (plan_) fftw_destroy_plan(static_cast<fftw_plan>(plan_));
}

struct FftPlanCache::Impl {
  mutable std::mutex mutex;  // guards the map and every FFTW planner call
  std::map<std::tuple<std::size_t, int, int>, std::shared_ptr<RealFftPlan>> plans;
  std::size_t created = 0;
  bool threads_ready = false;
  std::string pending_wisdom;  // imported before the next planner call
  bool wisdom_accepted = false;

  // Under `mutex`.
  void ImportPendingWisdom() {
    if (pending_wisdom.empty()) return;
    wisdom_accepted = fftw_import_wisdom_from_string(pending_wisdom.c_str()) != 0;
    pending_wisdom.clear();
  }
};

FftPlanCache::FftPlanCache() : impl_(std::make_unique<Impl>()) {}

FftPlanCache& FftPlanCache::Instance() {
  static FftPlanCache* cache = new FftPlanCache();  // never destroyed: plans may outlive main()
  return *cache;
}

std::shared_ptr<const RealFftPlan> FftPlanCache::Get(std::size_t n, FftPlacement placement,
                                                     int threads, FftRigor rigor) {
  if (threads < 1) threads = 1;
  const bool measure = rigor == FftRigor::kMeasure && n <= 65536;
  const auto key = std::make_tuple(n, static_cast<int>(placement) + (measure ? 2 : 0), threads);
  std::lock_guard<std::mutex> lock(impl_->mutex);
  if (auto it = impl_->plans.find(key); it != impl_->plans.end()) return it->second;
  if (!impl_->threads_ready) {
    fftw_init_threads();
    impl_->threads_ready = true;
  }
  impl_->ImportPendingWisdom();
  fftw_plan_with_nthreads(threads);
  const unsigned flags = measure ? FFTW_MEASURE : FFTW_ESTIMATE;
  const int ni = static_cast<int>(n);
  fftw_plan p = nullptr;
  // Plan on scratch arrays (FFTW_MEASURE overwrites them); fftw_malloc gives the alignment the
  // plan then assumes for every array passed to Execute().
  if (placement == FftPlacement::kOutOfPlace) {
    AlignedBuffer<double> in(n);
    AlignedBuffer<std::complex<double>> out(n / 2 + 1);
    p = fftw_plan_dft_r2c_1d(ni, in.data(), reinterpret_cast<fftw_complex*>(out.data()), flags);
  } else {
    AlignedBuffer<double> data(2 * (n / 2 + 1));
    p = fftw_plan_dft_r2c_1d(ni, data.data(), reinterpret_cast<fftw_complex*>(data.data()), flags);
  }
  if (!p) throw std::bad_alloc();
  auto plan = std::shared_ptr<RealFftPlan>(new RealFftPlan(), [this](RealFftPlan* q) {
    // Deleter runs when the last user drops it after Clear(): lock the planner again.
    std::lock_guard<std::mutex> l(impl_->mutex);
    delete q;
  });
  plan->plan_ = p;
  plan->n_ = n;
  plan->placement_ = placement;
  plan->threads_ = threads;
  ++impl_->created;
  impl_->plans.emplace(key, plan);
  return plan;
}

std::size_t FftPlanCache::size() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->plans.size();
}

std::size_t FftPlanCache::plans_created() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->created;
}

void FftPlanCache::SetWisdom(std::string wisdom) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->pending_wisdom = std::move(wisdom);
}

std::string FftPlanCache::ExportWisdom() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  if (impl_->created == 0) return {};
  char* text = fftw_export_wisdom_to_string();
  if (!text) return {};
  std::string out(text);
  fftw_free(text);  // fftw_export_wisdom_to_string's array is fftw_malloc'd
  return out;
}

bool FftPlanCache::wisdom_accepted() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->wisdom_accepted;
}

void FftPlanCache::Clear() {
  std::map<std::tuple<std::size_t, int, int>, std::shared_ptr<RealFftPlan>> doomed;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    doomed.swap(impl_->plans);
  }
  // `doomed` is released here, outside the lock (each deleter takes it).
}

}  // namespace roughvib::signal
