// Chunked TDMS import throughput and peak memory on a generated file (default 1 GiB in /tmp,
// deleted afterwards): every channel streamed in SI through the reader interface (OpenRecord,
// RecordSource::Read) in pieces of `block` values, as `roughvib import` reads it. Reference in the
// same run: a plain pread of the whole file (the I/O ceiling), so the figure that matters is the
// ratio.
//   ROUGHVIB_BENCH_TDMS_MIB=1024 build/bin/io_tdms_bench [--benchmark_format=json]
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/format.h"
#include "io/formats/tdms.h"
#include "tests/io/tdms_writer.h"

namespace {

using namespace roughvib::io;

constexpr int kChannels = 4;
constexpr std::uint64_t kValuesPerSegment =
    256 * 1024;  // per channel: 4 x 2 MiB = 8 MiB per segment

std::string g_path;
std::uint64_t g_bytes = 0;

double PeakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

// LabVIEW-style file: the first segment carries the metadata (4 DBL channels, wf_increment),
// every later segment only raw data (ToC = kTocRawData, object list and indexes inherited).
void Generate(const std::string& path, std::uint64_t target_bytes) {
  std::ofstream out(path, std::ios::binary);
  std::vector<double> v(kValuesPerSegment);
  std::uint64_t seg = 0, k0 = 0;
  while (g_bytes < target_bytes) {
    testing_tdms::Bytes raw;
    raw.b.reserve(kChannels * kValuesPerSegment * 8);
    for (int c = 0; c < kChannels; ++c)
      for (std::uint64_t k = 0; k < kValuesPerSegment; ++k)
        raw.put<double>(1e-6 * std::sin(1e-3 * double(k0 + k) + c), false);
    k0 += kValuesPerSegment;
    std::vector<std::uint8_t> bytes;
    if (seg == 0) {
      testing_tdms::Segment s;
      for (int c = 0; c < kChannels; ++c)
        s.objects.push_back(testing_tdms::Obj::Channel(
            "rig", "gauge" + std::to_string(c), tdms::DataType::kDouble, kValuesPerSegment,
            {{"wf_increment", 2e-6}, {"unit_string", "m"}}));
      s.raw = std::move(raw);
      bytes = s.bytes();
    } else {
      testing_tdms::Bytes lead;
      lead.b = {'T', 'D', 'S', 'm'};
      lead.put<std::uint32_t>(1u << 3, false);  // kTocRawData only
      lead.put<std::uint32_t>(4713, false);
      lead.put<std::uint64_t>(raw.b.size(), false);
      lead.put<std::uint64_t>(0, false);
      bytes = std::move(lead.b);
      bytes.insert(bytes.end(), raw.b.begin(), raw.b.end());
    }
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    g_bytes += bytes.size();
    ++seg;
  }
}

void BM_TdmsChunkedRead(benchmark::State& state) {
  const std::size_t block = static_cast<std::size_t>(state.range(0));
  std::uint64_t samples = 0;
  double checksum = 0;
  ImportOptions o;
  o.piece_bytes = block * sizeof(double);
  for (auto _ : state) {
    const auto source = OpenRecord(g_path, o);  // the reader interface, as `import` reads
    if (!source->streams()) throw std::runtime_error("TDMS source does not stream");
    source->Read([&](std::size_t, std::span<const double> b) {
      samples += b.size();
      checksum += b.front();
    });
  }
  benchmark::DoNotOptimize(checksum);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * g_bytes));
  state.counters["file_MiB"] = static_cast<double>(g_bytes) / (1 << 20);
  state.counters["samples"] =
      static_cast<double>(samples) / static_cast<double>(state.iterations());
  state.counters["peak_rss_MiB"] = PeakRssMiB();
}
BENCHMARK(BM_TdmsChunkedRead)  // values per piece; the source takes at most 1 << 16
    ->Arg(1 << 12)
    ->Arg(1 << 16)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2)
    ->UseRealTime();

void BM_RawPread(benchmark::State& state) {
  std::vector<char> buf(4 << 20);
  for (auto _ : state) {
    int fd = ::open(g_path.c_str(), O_RDONLY);
    std::uint64_t off = 0;
    for (ssize_t r; (r = ::pread(fd, buf.data(), buf.size(), static_cast<off_t>(off))) > 0;)
      off += static_cast<std::uint64_t>(r);
    ::close(fd);
    benchmark::DoNotOptimize(off);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * g_bytes));
  state.counters["peak_rss_MiB"] = PeakRssMiB();
}
BENCHMARK(BM_RawPread)->Unit(benchmark::kMillisecond)->Iterations(2)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  const char* mib = std::getenv("ROUGHVIB_BENCH_TDMS_MIB");
  const std::uint64_t target = (mib ? std::strtoull(mib, nullptr, 10) : 1024) << 20;
  g_path = (std::filesystem::temp_directory_path() /
            ("roughvib_bench_" + std::to_string(::getpid()) + ".tdms"))
               .string();
  Generate(g_path, target);
  std::fprintf(stderr,
               "io_tdms_bench: generated %s (%.1f MiB), peak RSS after generation %.1f MiB\n",
               g_path.c_str(), static_cast<double>(g_bytes) / (1 << 20), PeakRssMiB());
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::filesystem::remove(g_path);
  return 0;
}
