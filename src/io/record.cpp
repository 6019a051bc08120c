#include "io/record.h"

#include <algorithm>
#include <optional>

#include "common/errors.h"
#include "io/units.h"

namespace roughvib::io {

namespace {
template <typename R>
auto* FindChannel(R& record, const std::string& name) {
  for (auto& c : record.channels)
    if (c.name == name) return &c;
  return static_cast<decltype(&record.channels[0])>(nullptr);
}

// The channel names for a message: all of them up to 20, else the first 20 and the count (a MAT
// file can hold tens of thousands).
std::string ChannelList(const Record& r) {
  std::string known;
  for (std::size_t i = 0; i < r.channels.size() && i < 20; ++i)
    known += (known.empty() ? "\"" : ", \"") + r.channels[i].name + "\"";
  if (r.channels.size() > 20) known += ", ... (" + std::to_string(r.channels.size()) + " in all)";
  return known;
}

[[noreturn]] void Missing(const Record& r, const std::string& name) {
  throw Error(r.source_file + ": no channel \"" + name + "\" (channels: " + ChannelList(r) + ")");
}
}  // namespace

const Channel& Record::channel(const std::string& name) const {
  if (const Channel* c = FindChannel(*this, name)) return *c;
  Missing(*this, name);
}

Channel& Record::channel(const std::string& name) {
  if (Channel* c = FindChannel(*this, name)) return *c;
  Missing(*this, name);
}

bool Record::has_channel(const std::string& name) const { return FindChannel(*this, name); }

namespace {
// Rank of a channel as the vibration to analyse (lower is better), nullopt when it is none.
std::optional<int> VibrationRank(const Record& r, const Channel& c) {
  // A tachometer: the rpm channel, or a rotation speed by its SI unit or the file's (a record
  // written by another tool may keep "rpm" with no SI unit beside it).
  if (c.name == r.operating_point.rpm_channel ||
      QuantityOf(c.original_unit) == Quantity::kRotationSpeed)
    return std::nullopt;
  // A constant channel has no spectrum to analyse (a channel listed without its samples, as a
  // streamed HDF5 record's, is not judged by them).
  if (!c.samples.empty() && std::all_of(c.samples.begin(), c.samples.end(),
                                        [&](double v) { return v == c.samples.front(); }))
    return std::nullopt;
  const std::optional<Quantity> q = c.quantity();
  if (!q) return 3;
  switch (*q) {
    case Quantity::kDisplacement:
      return 0;
    case Quantity::kVelocity:
      return 1;
    case Quantity::kAcceleration:
      return 2;
    case Quantity::kVoltage:
    case Quantity::kRatio:
      return 3;
    case Quantity::kTime:
    case Quantity::kRotationSpeed:
    case Quantity::kAngularVelocity:
    case Quantity::kAngle:
    case Quantity::kTemperature:
      return std::nullopt;
    default:
      return 4;
  }
}

const char* RankName(int rank) {
  switch (rank) {
    case 0:
      return "displacement";
    case 1:
      return "velocity";
    case 2:
      return "acceleration";
    case 3:
      return "vibration (no stated quantity)";
    default:
      return "other physical";
  }
}
}  // namespace

ChannelChoice ChooseAnalysisChannel(const Record& r, const std::string& wanted,
                                    const std::string& where, const std::string& hint) {
  const std::string names = ChannelList(r);
  if (!wanted.empty()) {
    if (!r.has_channel(wanted))
      throw Error(where + ": no channel \"" + wanted + "\" (channels: " + names + ")");
    return {&r.channel(wanted), "as asked"};
  }
  if (r.has_channel("displacement"))
    return {&r.channel("displacement"), "the channel named displacement"};
  int best = 99;
  std::vector<const Channel*> of_best;
  for (const auto& c : r.channels) {
    const auto rank = VibrationRank(r, c);
    if (!rank) continue;
    if (*rank < best) best = *rank, of_best.clear();
    if (*rank == best) of_best.push_back(&c);
  }
  if (of_best.empty())
    throw Error(where + ": which channel? none of the channels (" + names +
                ") is a vibration signal (all are tachometer, time, angle or constant channels); " +
                hint);
  const std::string kind = RankName(best);
  if (of_best.size() == 1) return {of_best.front(), "the only " + kind + " channel"};
  std::string others;
  for (std::size_t i = 1; i < of_best.size(); ++i)
    others += (others.empty() ? "" : ", ") + of_best[i]->name;
  return {of_best.front(), "the first of " + std::to_string(of_best.size()) + " " + kind +
                               " channels (also " + others + "); " + hint + " to pick another"};
}

}  // namespace roughvib::io
