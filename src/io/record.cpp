#include "io/record.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <initializer_list>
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

StateLevels FindStateLevels(std::span<const double> x) {
  StateLevels out;
  // Empty, or a NaN/inf sample (no histogram of it): not two-level.
  if (x.empty() || !std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); }))
    return out;
  const auto [lo_it, hi_it] = std::minmax_element(x.begin(), x.end());
  const double lo = *lo_it, hi = *hi_it;
  out.low = lo, out.high = hi;
  if (!(hi > lo) || !std::isfinite(hi - lo)) return out;
  // Histogram over [lo, hi]; the fullest bin of each half, then the mean of its samples.
  const double w = (hi - lo) / static_cast<double>(kStateLevelBins);
  auto bin = [&](double v) {
    return std::min(kStateLevelBins - 1, static_cast<std::size_t>((v - lo) / w));
  };
  std::vector<std::size_t> count(kStateLevelBins, 0);
  for (double v : x) ++count[bin(v)];
  const std::size_t half = kStateLevelBins / 2;
  const auto lo_bin = static_cast<std::size_t>(
      std::max_element(count.begin(), count.begin() + half) - count.begin());
  const auto hi_bin =
      static_cast<std::size_t>(std::max_element(count.begin() + half, count.end()) - count.begin());
  double s_lo = 0, s_hi = 0;
  for (double v : x) {
    if (bin(v) == lo_bin) s_lo += v;
    if (bin(v) == hi_bin) s_hi += v;
  }
  out.low = s_lo / static_cast<double>(count[lo_bin]);
  out.high = s_hi / static_cast<double>(count[hi_bin]);
  const double band = kStateBand * (out.high - out.low);
  for (double v : x) {
    if (std::abs(v - out.low) <= band)
      ++out.low_count;
    else if (std::abs(v - out.high) <= band)
      ++out.high_count;
  }
  out.fraction_near =
      static_cast<double>(out.low_count + out.high_count) / static_cast<double>(x.size());
  out.two_level = out.fraction_near >= kTwoLevelFraction && out.low_count > 0 && out.high_count > 0;
  return out;
}

namespace {
// The words of a channel name, lower case: split at anything but a letter or digit, between a
// letter and a digit, and before an upper-case letter that follows a lower-case one.
std::vector<std::string> NameWords(std::string_view name) {
  std::vector<std::string> words;
  std::string cur;
  char prev = 0;
  for (char c : name) {
    const auto u = static_cast<unsigned char>(c);
    const bool alnum = std::isalnum(u) != 0;
    const bool split = !alnum ||
                       (prev && ((std::isdigit(u) != 0) !=
                                 (std::isdigit(static_cast<unsigned char>(prev)) != 0))) ||
                       (std::isupper(u) && std::islower(static_cast<unsigned char>(prev)));
    if (split && !cur.empty()) words.push_back(cur), cur.clear();
    if (alnum) cur += static_cast<char>(std::tolower(u));
    prev = alnum ? c : 0;
  }
  if (!cur.empty()) words.push_back(cur);
  return words;
}

bool HasWord(const std::vector<std::string>& words, std::initializer_list<std::string_view> any) {
  for (const auto& w : words)
    for (std::string_view a : any)
      if (w == a) return true;
  return false;
}

bool IsRotationSpeedUnit(const Channel& c) {
  return c.quantity() == Quantity::kRotationSpeed ||
         QuantityOf(c.original_unit) == Quantity::kRotationSpeed;
}

// No stated vibration quantity: no unit, a voltage or a ratio (what a tachometer output is).
bool UnitMayBeTachometer(const Channel& c) {
  const auto q = c.quantity();
  return c.unit.empty() || q == Quantity::kVoltage || q == Quantity::kRatio;
}

bool IsConstant(const Channel& c) {
  return !c.samples.empty() && std::all_of(c.samples.begin(), c.samples.end(),
                                           [&](double v) { return v == c.samples.front(); });
}

// A speed without a unit: every sample > 0 and not all the same (a vibration crosses zero).
bool LooksLikeSpeed(const Channel& c) {
  return c.unit.empty() && !c.samples.empty() && !IsConstant(c) &&
         std::all_of(c.samples.begin(), c.samples.end(), [](double v) { return v > 0; });
}

std::string UnitText(const Channel& c) {
  return c.original_unit.empty() ? c.unit : c.original_unit;
}
}  // namespace

bool NamedLikeTachometer(std::string_view name) {
  const auto w = NameWords(name);
  if (HasWord(w, {"tach", "tacho", "tachometer", "rpm", "keyphasor", "keyphase", "trigger", "trig",
                  "encoder"}))
    return true;
  for (std::size_t i = 1; i < w.size(); ++i)
    if ((w[i] == "rev" || w[i] == "revolution") &&
        (w[i - 1] == "1" || w[i - 1] == "per" || w[i - 1] == "once"))
      return true;
  return false;
}

std::optional<Tachometer> FindTachometer(const Record& r) {
  auto pulses = [](const Channel& c) {
    return !c.samples.empty() && UnitMayBeTachometer(c) && FindStateLevels(c.samples).two_level;
  };
  if (const auto& n = r.operating_point.rpm_channel; !n.empty() && r.has_channel(n)) {
    const Channel& c = r.channel(n);
    if (!IsRotationSpeedUnit(c) && pulses(c))
      return Tachometer{&c, TachometerKind::kPulseTrain, "named by rpm_channel, a pulse train"};
    return Tachometer{&c, TachometerKind::kRotationSpeed, "named by rpm_channel"};
  }
  for (const auto& c : r.channels)
    if (IsRotationSpeedUnit(c))
      return Tachometer{&c, TachometerKind::kRotationSpeed, "unit " + UnitText(c)};
  for (const auto& c : r.channels) {
    if (!NamedLikeTachometer(c.name)) continue;
    if (pulses(c))
      return Tachometer{&c, TachometerKind::kPulseTrain,
                        "named like a tachometer, a two-level pulse train"};
    if (LooksLikeSpeed(c))
      return Tachometer{&c, TachometerKind::kRotationSpeed,
                        "named like a tachometer, positive samples without a unit (rpm)"};
  }
  return std::nullopt;
}

namespace {
// Why a channel is a timer or counter ("" when it is not): its name, or integer samples that
// only grow (a counter that wraps falls at most once per 1000 samples).
std::string CounterReason(const Channel& c) {
  const auto w = NameWords(c.name);
  if (HasWord(w,
              {"counter", "count", "cnt", "timer", "timestamp", "tick", "ticks", "index", "idx"}) ||
      (HasWord(w, {"sample", "samples"}) && HasWord(w, {"no", "nr", "num", "number", "n"})))
    return "counter or timer (its name)";
  if (c.samples.size() < 3 || IsConstant(c)) return "";
  std::size_t falls = 0, rises = 0;
  for (std::size_t k = 0; k < c.samples.size(); ++k) {
    if (c.samples[k] != std::round(c.samples[k])) return "";
    if (k == 0) continue;
    if (c.samples[k] < c.samples[k - 1]) ++falls;
    if (c.samples[k] > c.samples[k - 1]) ++rises;
  }
  if (falls > c.samples.size() / 1000 || rises < c.samples.size() / 2) return "";
  return "counter or timer (integer samples that only grow)";
}

// Rank of a channel as the vibration to analyse (lower is better), or why it is none.
struct Rank {
  std::optional<int> rank;
  std::string why_not;
};
Rank VibrationRank(const Channel& c, const std::optional<Tachometer>& tach) {
  if (tach && tach->channel == &c) return {std::nullopt, "tachometer: " + tach->reason};
  // Any rotation speed is a tachometer's, even a second one.
  if (IsRotationSpeedUnit(c)) return {std::nullopt, "tachometer: unit " + UnitText(c)};
  // A constant channel has no spectrum to analyse (a channel listed without its samples, as a
  // streamed HDF5 record's, is not judged by them).
  if (IsConstant(c)) return {std::nullopt, "constant"};
  const std::optional<Quantity> q = c.quantity();
  if (!q || *q == Quantity::kVoltage || *q == Quantity::kRatio) {
    if (std::string why = CounterReason(c); !why.empty()) return {std::nullopt, why};
    return {3, ""};
  }
  switch (*q) {
    case Quantity::kDisplacement:
      return {0, ""};
    case Quantity::kVelocity:
      return {1, ""};
    case Quantity::kAcceleration:
      return {2, ""};
    case Quantity::kTime:
    case Quantity::kRotationSpeed:
    case Quantity::kAngularVelocity:
    case Quantity::kAngle:
    case Quantity::kTemperature:
      return {std::nullopt, std::string(QuantityName(*q)) + " (unit " + UnitText(c) + ")"};
    default:
      return {4, ""};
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
    return {&r.channel(wanted), "as asked", {}, ""};
  }
  if (r.has_channel("displacement"))
    return {&r.channel("displacement"), "the channel named displacement", {}, ""};
  const std::optional<Tachometer> tach = FindTachometer(r);
  std::vector<Rank> ranks;
  int best = 99;
  std::size_t candidates = 0;
  for (const auto& c : r.channels) {
    ranks.push_back(VibrationRank(c, tach));
    if (!ranks.back().rank) continue;
    ++candidates;
    best = std::min(best, *ranks.back().rank);
  }
  if (candidates == 0)
    throw Error(where + ": which channel? none of the channels (" + names +
                ") is a vibration signal (all are tachometer, timer, counter, time, angle or "
                "constant channels); " +
                hint);
  ChannelChoice out;
  std::vector<std::string> of_best;
  std::size_t chosen = 0;
  for (std::size_t i = 0; i < r.channels.size(); ++i) {
    const auto& rank = ranks[i];
    if (rank.rank && *rank.rank == best) {
      if (of_best.empty()) out.channel = &r.channels[i], chosen = i;
      of_best.push_back(r.channels[i].name);
      if (of_best.size() == 1) continue;
    }
    out.skipped.emplace_back(r.channels[i].name, !rank.rank ? rank.why_not
                                                 : *rank.rank == best
                                                     ? "stored after it"
                                                     : std::string(RankName(*rank.rank)) +
                                                           ", ranked below " + RankName(best));
  }
  const std::string kind = RankName(best);
  if (of_best.size() == 1) {
    out.reason = "the only " + kind + " channel";
  } else {
    std::string others;
    for (std::size_t i = 1; i < of_best.size(); ++i) others += (i > 1 ? ", " : "") + of_best[i];
    out.reason = "the first of " + std::to_string(of_best.size()) + " " + kind +
                 " channels (also " + others + "); " + hint + " to pick another";
  }
  if (candidates > 1 || chosen > 0) {
    std::string skipped;
    for (const auto& [name, why] : out.skipped)
      skipped += (skipped.empty() ? "" : "; ") + ("\"" + name + "\" (" + why + ")");
    out.warning = "analysed channel \"" + out.channel->name + "\" (" + out.reason + "), skipped " +
                  skipped + (of_best.size() > 1 ? "" : "; " + hint + " to pick another");
  }
  return out;
}

}  // namespace roughvib::io
