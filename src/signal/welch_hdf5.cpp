#include "signal/welch_hdf5.h"

#include <algorithm>
#include <chrono>
#include <vector>

#include "common/errors.h"
#include "io/hdf5_tree.h"

namespace roughvib::signal {

WelchResult StreamWelchHdf5(const std::string& path, const std::string& channel,
                            const WelchOptions& options, const WelchStreamOptions& stream,
                            WelchStreamSummary* summary) {
  if (stream.chunk_samples == 0) throw Error("chunk_samples = 0; expected >= 1");
  io::Hdf5ChannelStream in(path, channel);
  WelchAccumulator acc(1.0 / in.dt_s(), options);
  const std::size_t hchunk = std::max<std::size_t>(1, in.chunk_samples());
  const std::size_t n = (stream.chunk_samples + hchunk - 1) / hchunk * hchunk;
  std::vector<double> buf(
      static_cast<std::size_t>(std::min<std::uint64_t>(n, std::max<std::uint64_t>(1, in.size()))));
  WelchStreamSummary s;
  s.buffer_samples = buf.size();
  using Clock = std::chrono::steady_clock;
  const ProgressReporter progress(stream.progress, "welch");
  for (std::uint64_t at = 0; at < in.size();) {
    const std::size_t take =
        static_cast<std::size_t>(std::min<std::uint64_t>(buf.size(), in.size() - at));
    const auto t0 = Clock::now();
    in.Read(at, take, buf.data());
    const auto t1 = Clock::now();
    try {
      acc.Add(std::span<const double>(buf.data(), take));
    } catch (const Error& e) {
      throw Error(path + ": channel \"" + channel + "\": " + e.what());
    }
    s.read_s += std::chrono::duration<double>(t1 - t0).count();
    s.compute_s += std::chrono::duration<double>(Clock::now() - t1).count();
    at += take;
    ++s.reads;
    progress.Update(static_cast<double>(at), static_cast<double>(in.size()), "samples");
  }
  s.samples = in.size();
  if (summary) *summary = s;
  return acc.Result();
}

}  // namespace roughvib::signal
