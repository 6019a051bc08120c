// Import of a large CSV into an HDF5 record: throughput [MB/s of CSV text] and peak resident
// memory of the importing process (issue 3: 1 GiB, peak RSS < 256 MiB, >= 150 MB/s).
//
// The CSV (time_s, gap [um], force (mN); ~34 bytes per row) is generated in /tmp at the start
// and deleted at the end. Each measured import runs in a forked child so that its peak RSS
// (wait4 -> ru_maxrss) is the import's alone. Two references are measured in the same run:
// reading the file without parsing (the I/O floor) and parsing without writing HDF5.
//   build/bin/bench_io_import                       (1024 MiB)
//   ROUGHVIB_BENCH_CSV_MIB=64 build/bin/bench_io_import   (quick look)
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <span>
#include <stdexcept>
#include <string>

#include "io/import.h"

namespace {

std::size_t TargetBytes() {
  const char* e = std::getenv("ROUGHVIB_BENCH_CSV_MIB");
  return static_cast<std::size_t>(e ? std::atoll(e) : 1024) << 20;
}

struct Files {
  std::string csv, h5;
  std::size_t bytes = 0, rows = 0;
  Files() {
    const std::string stem = "/tmp/roughvib-bench-io-" + std::to_string(::getpid());
    csv = stem + ".csv";
    h5 = stem + ".h5";
    Generate();
  }
  ~Files() {
    std::filesystem::remove(csv);
    std::filesystem::remove(h5);
  }
  void Generate() {
    std::FILE* f = std::fopen(csv.c_str(), "wb");
    if (!f) throw std::runtime_error("cannot create " + csv);
    std::string buf =
        "# load_N: 0.45\n# speed_m_s: 16\n# surface: SP400\n# gauge_range_m: 50e-6\n"
        "time_s,gap [um],force (mN)\n";
    const std::size_t target = TargetBytes();
    std::uint64_t lcg = 12345;
    char num[64];
    while (bytes < target) {
      for (int r = 0; r < 4096; ++r, ++rows) {
        lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
        const double noise = static_cast<double>(lcg >> 11) * 0x1.0p-53 - 0.5;
        const double t = static_cast<double>(rows) * 4e-5;  // 25 kHz
        const double gap = 20.0 * std::sin(2 * 3.141592653589793 * 120.0 * t) + noise;
        const double force = 450.0 + 5.0 * noise;
        auto put = [&](double v, int decimals, char end) {
          char* p = std::to_chars(num, num + sizeof num, v, std::chars_format::fixed, decimals).ptr;
          *p++ = end;
          buf.append(num, p);
        };
        put(t, 6, ',');
        put(gap, 6, ',');
        put(force, 3, '\n');
      }
      std::fwrite(buf.data(), 1, buf.size(), f);
      bytes += buf.size();
      buf.clear();
    }
    std::fclose(f);
  }
};

Files& Data() {
  static Files files;
  return files;
}

// Runs body() in a child; returns wall seconds, sets peak RSS of the child [MiB].
template <typename F>
double InChild(F&& body, double* rss_MiB, double* cpu_s = nullptr) {
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    int code = 0;
    try {
      body();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench child: %s\n", e.what());
      code = 1;
    }
    std::_Exit(code);
  }
  int status = 0;
  struct rusage ru {};
  ::wait4(pid, &status, 0, &ru);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw std::runtime_error("child failed");
  *rss_MiB = static_cast<double>(ru.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
  if (cpu_s)
    *cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
             1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  return s;
}

// MB_per_s: wall clock (what a user waits; depends on the machine's load). MB_per_cpu_s: per
// second of the child's CPU time (user + system), the figure that survives a shared machine.
void Report(benchmark::State& state, double seconds, double rss, double cpu) {
  state.SetIterationTime(seconds);
  state.counters["MB_per_cpu_s"] = static_cast<double>(Data().bytes) / 1e6 / cpu;
  state.counters["MB_per_s"] = static_cast<double>(Data().bytes) / 1e6 / seconds;
  state.counters["peak_RSS_MiB"] = rss;
  state.counters["CSV_MiB"] = static_cast<double>(Data().bytes) / (1 << 20);
  state.counters["rows"] = static_cast<double>(Data().rows);
}

// I/O floor: read the file in 8 MiB pieces and count lines.
void BM_ReadOnly(benchmark::State& state) {
  Files& d = Data();
  for (auto _ : state) {
    double rss = 0, cpu = 0;
    const double s = InChild(
        [&] {
          std::ifstream in(d.csv, std::ios::binary);
          std::string buf(8u << 20, '\0');
          std::size_t lines = 0;
          while (in.read(buf.data(), static_cast<std::streamsize>(buf.size())) || in.gcount() > 0) {
            const char* p = buf.data();
            const char* end = p + in.gcount();
            while ((p = static_cast<const char*>(
                        std::memchr(p, '\n', static_cast<std::size_t>(end - p)))))
              ++lines, ++p;
          }
          benchmark::DoNotOptimize(lines);
        },
        &rss, &cpu);
    Report(state, s, rss, cpu);
  }
}

// Parse only (streamed, samples dropped per piece): the parser's share of the import.
void BM_ParseOnly(benchmark::State& state) {
  Files& d = Data();
  for (auto _ : state) {
    double rss = 0, cpu = 0;
    const double s = InChild(
        [&] {
          // The reader interface, as `import` reads: each piece handed over, then dropped.
          const auto source = roughvib::io::OpenRecord(d.csv);
          if (!source->streams()) throw std::runtime_error("CSV source does not stream");
          std::size_t n = 0;
          source->Read([&](std::size_t, std::span<const double> piece) { n += piece.size(); });
          benchmark::DoNotOptimize(n);
        },
        &rss, &cpu);
    Report(state, s, rss, cpu);
  }
}

// The figure: CSV -> HDF5 record (shuffle + deflate level 1), streamed.
void BM_ImportCsvToHdf5(benchmark::State& state) {
  Files& d = Data();
  for (auto _ : state) {
    double rss = 0, cpu = 0;
    const double s = InChild(
        [&] {
          roughvib::io::ImportSettings settings;
          if (const char* e = std::getenv("ROUGHVIB_BENCH_DEFLATE"))
            settings.write.deflate_level = std::atoi(e);
          if (const char* e = std::getenv("ROUGHVIB_BENCH_SHUFFLE"))
            settings.write.shuffle = std::atoi(e) != 0;
          if (const char* e = std::getenv("ROUGHVIB_BENCH_RLE"))
            settings.write.deflate_rle = std::atoi(e) != 0;
          const auto sum = roughvib::io::ImportToHdf5(d.csv, d.h5, settings);
          if (!sum.streamed) throw std::runtime_error("not streamed");
        },
        &rss, &cpu);
    Report(state, s, rss, cpu);
    state.counters["HDF5_MiB"] = static_cast<double>(std::filesystem::file_size(d.h5)) / (1 << 20);
    if (rss >= 256) state.SkipWithError("peak RSS >= 256 MiB");
  }
}

BENCHMARK(BM_ReadOnly)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_ParseOnly)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_ImportCsvToHdf5)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
