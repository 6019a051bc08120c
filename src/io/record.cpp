#include "io/record.h"

#include "common/errors.h"

namespace roughvib::io {

namespace {
template <typename R>
auto* FindChannel(R& record, const std::string& name) {
  for (auto& c : record.channels)
    if (c.name == name) return &c;
  return static_cast<decltype(&record.channels[0])>(nullptr);
}

[[noreturn]] void Missing(const Record& r, const std::string& name) {
  std::string known;
  for (const auto& c : r.channels) known += (known.empty() ? "" : ", ") + ("\"" + c.name + "\"");
  throw Error(r.source_file + ": no channel \"" + name + "\" (channels: " + known + ")");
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

const Channel& PickAnalysisChannel(const Record& r, const std::string& wanted, const std::string& where,
                                   const std::string& hint) {
  std::string names;
  for (const auto& c : r.channels) names += (names.empty() ? "\"" : ", \"") + c.name + "\"";
  if (!wanted.empty()) {
    if (!r.has_channel(wanted))
      throw Error(where + ": no channel \"" + wanted + "\" (channels: " + names + ")");
    return r.channel(wanted);
  }
  if (r.has_channel("displacement")) return r.channel("displacement");
  std::vector<const Channel*> candidates;
  for (const auto& c : r.channels)
    if (c.name != r.operating_point.rpm_channel && c.unit != "1/s" && c.original_unit != "rpm") candidates.push_back(&c);
  if (candidates.size() == 1) return *candidates.front();
  throw Error(where + ": which channel? no \"displacement\" channel and " + std::to_string(candidates.size()) +
              " candidates (channels: " + names + "); " + hint);
}

}  // namespace roughvib::io
