// Times one spectrum of a raw little-endian float64 file and reports JSON on stdout:
//   signal_bench MODE INPUT OUTPUT [--fs HZ] [--segment N] [--overlap N] [--window NAME]
//                [--threads T] [--detrend none|constant|linear]
// MODE: amplitude (single-sided amplitude spectrum of the whole record), welch (PSD, density) or
// peaks (the record analysis of `roughvib peaks`, signal::AnalysePeaks with its defaults; --rpm
// for order labels; OUTPUT gets the peak frequencies).
// OUTPUT receives the result as raw float64 (for the comparison in signal_bench.py). Timing
// covers the computation only (not reading or writing): cold_s is the first call (with FFTW
// planning), compute_s the second; peak memory is the process's maximum RSS.
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/parallel.h"
#include "signal/signal.h"

namespace rs = roughvib::signal;

namespace {

std::vector<double> ReadRaw(const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw roughvib::Error("cannot open " + path);
  std::fseek(f, 0, SEEK_END);
  const long bytes = std::ftell(f);
  std::fseek(f, 0, SEEK_SET);
  std::vector<double> x(static_cast<std::size_t>(bytes) / sizeof(double));
  const std::size_t got = std::fread(x.data(), sizeof(double), x.size(), f);
  std::fclose(f);
  if (got != x.size()) throw roughvib::Error("short read from " + path);
  return x;
}

void WriteRaw(const std::string& path, const std::vector<double>& v) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw roughvib::Error("cannot write " + path);
  std::fwrite(v.data(), sizeof(double), v.size(), f);
  std::fclose(f);
}

long MaxRssKiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 4) {
      std::cerr << "usage: signal_bench amplitude|welch INPUT OUTPUT [--fs HZ] [--segment N] "
                   "[--overlap N] [--window NAME] [--threads T] [--detrend D]\n";
      return 2;
    }
    const std::string mode = argv[1], input = argv[2], output = argv[3];
    double fs = 1.0;
    std::size_t segment = 4096, overlap = 2048;
    std::string window = "hann", detrend = "constant";
    std::optional<int> threads;  // absent: all cores
    std::optional<double> rpm;
    for (int i = 4; i + 1 < argc; i += 2) {
      const std::string k = argv[i], v = argv[i + 1];
      if (k == "--fs")
        fs = std::stod(v);
      else if (k == "--segment")
        segment = std::stoul(v);
      else if (k == "--overlap")
        overlap = std::stoul(v);
      else if (k == "--window")
        window = v;
      else if (k == "--threads")
        threads = std::stoi(v);
      else if (k == "--detrend")
        detrend = v;
      else if (k == "--rpm")
        rpm = std::stod(v);
      else
        throw roughvib::Error("unknown option " + k);
    }
    const auto t_read = std::chrono::steady_clock::now();
    const std::vector<double> x = ReadRaw(input);
    std::vector<double> out;
    nlohmann::json j;
    // Run twice: the first (cold) call includes FFTW planning (made once per size and cached),
    // the second (warm) is what every further record of that size costs.
    std::vector<double> times;
    for (int rep = 0; rep < 2; ++rep) {
      const auto t0 = std::chrono::steady_clock::now();
      if (mode == "amplitude") {
        rs::AmplitudeSpectrumOptions o;
        o.window = rs::ParseWindow(window);
        o.detrend = rs::ParseDetrend(detrend);
        o.threads = threads;
        auto r = rs::ComputeAmplitudeSpectrum(x, fs, o);
        out = std::move(r.amplitude);
      } else if (mode == "welch") {
        rs::WelchOptions o;
        o.segment_length = segment;
        o.overlap = overlap;
        o.window = rs::ParseWindow(window);
        o.detrend = rs::ParseDetrend(detrend);
        o.threads = threads;
        auto r = rs::ComputeWelch(x, fs, o);
        j["segments"] = r.segments;
        out = std::move(r.psd);
      } else if (mode == "peaks") {
        rs::RecordPeakOptions o;
        o.peaks.spectrum.window = rs::ParseWindow(window);
        o.peaks.spectrum.threads = threads;
        rs::RecordSpeed speed;
        speed.rpm = rpm;
        const auto r = rs::AnalysePeaks(x, fs, 0.0, speed, o);
        out.clear();
        for (const auto& p : r.peaks.peaks) out.push_back(p.frequency_Hz);
        j["peaks"] = out.size();
      } else {
        throw roughvib::Error("mode = \"" + mode + "\"; expected amplitude, welch or peaks");
      }
      const auto t1 = std::chrono::steady_clock::now();
      times.push_back(std::chrono::duration<double>(t1 - t0).count());
      if (rep == 0) j["read_s"] = std::chrono::duration<double>(t0 - t_read).count();
    }
    WriteRaw(output, out);
    j["tool"] = "roughvib";
    j["mode"] = mode;
    j["samples"] = x.size();
    j["threads"] = roughvib::ThreadCount(threads);
    j["cold_s"] = times[0];
    j["compute_s"] = times[1];
    j["max_rss_MiB"] = static_cast<double>(MaxRssKiB()) / 1024.0;
    std::cout << j.dump() << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "signal_bench: " << e.what() << "\n";
    return 2;
  }
}
