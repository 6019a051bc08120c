#include "io/record.h"

#include "model/errors.h"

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

}  // namespace roughvib::io
