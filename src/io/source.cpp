#include "io/source.h"

#include <utility>

namespace roughvib::io {

Record RecordSource::ReadAll() {
  std::vector<std::vector<double>> samples(header().channels.size());
  for (std::size_t k = 0; k < samples.size(); ++k)
    if (const auto n = sample_count(k)) samples[k].reserve(*n);
  Read([&](std::size_t k, std::span<const double> piece) {
    samples[k].insert(samples[k].end(), piece.begin(), piece.end());
  });
  Record r = header();
  for (std::size_t k = 0; k < samples.size(); ++k) r.channels[k].samples = std::move(samples[k]);
  return r;
}

namespace {

class WholeSource final : public RecordSource {
 public:
  WholeSource(Record record, std::string format)
      : RecordSource(std::move(format)), record_(std::move(record)) {
    for (Channel& c : record_.channels) {
      samples_.push_back(std::move(c.samples));
      c.samples.clear();
    }
  }
  const Record& header() const override { return record_; }
  bool header_final() const override { return true; }
  std::optional<std::uint64_t> sample_count(std::size_t k) const override {
    return samples_.at(k).size();
  }
  bool streams() const override { return false; }
  void Read(const SampleSink& sink) override {
    for (std::size_t k = 0; k < samples_.size(); ++k) sink(k, samples_[k]);
  }
  Record ReadAll() override {
    for (std::size_t k = 0; k < samples_.size(); ++k)
      record_.channels[k].samples = std::move(samples_[k]);
    return std::move(record_);
  }

 private:
  Record record_;
  std::vector<std::vector<double>> samples_;
};

}  // namespace

std::unique_ptr<RecordSource> WholeRecordSource(Record record, std::string format) {
  return std::make_unique<WholeSource>(std::move(record), std::move(format));
}

}  // namespace roughvib::io
