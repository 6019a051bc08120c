// Welch streamed from an HDF5 record by hyperslabs (signal/welch_hdf5.h) against the in-memory
// ComputeWelch on the same samples.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "common/errors.h"
#include "common/progress.h"
#include "io/hdf5_record.h"
#include "signal/welch.h"
#include "signal/welch_hdf5.h"

namespace roughvib::signal {
namespace {

class WelchHdf5 : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (std::filesystem::temp_directory_path() /
             ("roughvib-welch-hdf5-" + std::to_string(std::random_device{}()) + ".h5"))
                .string();
    io::Record r;
    io::Channel c;
    c.name =
        std::string("displacement");  // move-assigned: GCC 12 -Wrestrict misfires on = "literal"
    c.unit = std::string("m");
    c.dt_s = 1.0 / 50000.0;
    std::mt19937_64 gen(3);
    std::normal_distribution<double> noise(0.0, 1.0);
    c.samples.resize(1'000'003);  // not a multiple of any chunk or segment step
    for (std::size_t k = 0; k < c.samples.size(); ++k)
      c.samples[k] = std::sin(2 * M_PI * 1234.0 * k * c.dt_s) + 0.1 * noise(gen);
    samples_ = c.samples;
    r.channels.push_back(std::move(c));
    io::Hdf5WriteOptions wo;
    wo.chunk_samples = 4096;
    io::WriteHdf5Record(r, path_, wo);
  }
  void TearDown() override { std::filesystem::remove(path_); }
  std::string path_;
  std::vector<double> samples_;
};

TEST_F(WelchHdf5, StreamedEqualsInMemoryWithBoundedBuffer) {
  WelchOptions o;
  o.segment_length = 2048;
  o.overlap = 1500;  // step 548: segments straddle every read boundary
  o.window = WindowType::kBlackmanHarris;
  o.confidence_level = 0.9;
  // The record stores dt_s; the stream uses fs = 1 / dt_s (not always 50000 to the last bit).
  const WelchResult ref = ComputeWelch(samples_, 1.0 / (1.0 / 50000.0), o);
  WelchStreamOptions so;
  so.chunk_samples = 10000;  // rounded up to whole 4096-sample HDF5 chunks: 12288
  WelchStreamSummary sum;
  const WelchResult got = StreamWelchHdf5(path_, "displacement", o, so, &sum);
  // The memory bound: one 12288-sample buffer for a 1e6-sample record.
  EXPECT_EQ(sum.buffer_samples, 12288u);
  EXPECT_EQ(sum.reads, (samples_.size() + 12287) / 12288);
  EXPECT_EQ(sum.samples, samples_.size());
  ASSERT_EQ(got.psd.size(), ref.psd.size());
  EXPECT_EQ(got.segments, ref.segments);
  // Same segments, same FFTs; only the order of the per-bin sums differs (threads over segments
  // inside a chunk): ~K eps relative with K = 1821 segments, far below 1e-12.
  double worst = 0;
  std::size_t frequency_mismatches = 0;
  for (std::size_t k = 0; k < ref.psd.size(); ++k) {
    worst = std::max(worst, std::abs(got.psd[k] - ref.psd[k]) / ref.psd[k]);
    if (got.frequency_Hz[k] != ref.frequency_Hz[k]) ++frequency_mismatches;
  }
  EXPECT_EQ(frequency_mismatches, 0u);
  EXPECT_LT(worst, 1e-12);
  EXPECT_NEAR(got.upper[100] / ref.upper[100], 1.0, 1e-12);
}

// Remembers what the stream reported.
class RecordingProgress : public Progress {
 public:
  void Update(std::string_view task, double done, double total, std::string_view detail) override {
    updates.push_back({std::string(task), done, total, std::string(detail)});
  }
  void Note(std::string_view, std::string_view) override { ++notes; }
  void Done(std::string_view task) override { done.push_back(std::string(task)); }
  struct U {
    std::string task;
    double done, total;
    std::string detail;
  };
  std::vector<U> updates;
  std::vector<std::string> done;
  int notes = 0;
};

TEST_F(WelchHdf5, ReportsSamplesStreamedAfterEachRead) {
  RecordingProgress p;
  WelchOptions o;
  o.segment_length = 2048;
  WelchStreamOptions so;
  so.chunk_samples = 200000;  // 49 HDF5 chunks: 200704 samples a read, 5 reads
  so.progress = &p;
  WelchStreamSummary sum;
  StreamWelchHdf5(path_, "displacement", o, so, &sum);
  ASSERT_EQ(p.updates.size(), sum.reads);
  EXPECT_EQ(sum.reads, 5u);
  for (std::size_t i = 0; i < p.updates.size(); ++i) {
    EXPECT_EQ(p.updates[i].task, "welch");
    EXPECT_EQ(p.updates[i].detail, "samples");
    EXPECT_EQ(p.updates[i].total, static_cast<double>(samples_.size()));
    EXPECT_EQ(p.updates[i].done, std::min<double>(200704.0 * (i + 1), samples_.size()));
  }
  EXPECT_EQ(p.done, std::vector<std::string>{"welch"});
  EXPECT_EQ(p.notes, 0);
}

TEST_F(WelchHdf5, ProgressIsDoneOnFailureToo) {
  RecordingProgress p;
  WelchOptions o;
  o.segment_length = 2'000'000;  // longer than the record: the accumulator throws at the end
  WelchStreamOptions so;
  so.progress = &p;
  EXPECT_THROW(StreamWelchHdf5(path_, "displacement", o, so), Error);
  EXPECT_EQ(p.done, std::vector<std::string>{"welch"});
}

TEST_F(WelchHdf5, ErrorsNameFileAndChannel) {
  try {
    StreamWelchHdf5(path_, "force", WelchOptions{});
    FAIL() << "no throw";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path_), std::string::npos) << m;
    EXPECT_NE(m.find("no channel \"force\" (channels: \"displacement\")"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace roughvib::signal
