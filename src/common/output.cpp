#include "common/output.h"

namespace roughvib::output {

const char* KindName(Kind k) {
  switch (k) {
    case Kind::kNumber:
      return "number";
    case Kind::kInteger:
      return "integer";
    case Kind::kBoolean:
      return "boolean";
    case Kind::kString:
      return "string";
    case Kind::kNumbers:
      return "array of numbers";
    case Kind::kStrings:
      return "array of strings";
    case Kind::kObject:
      return "object";
    case Kind::kObjects:
      return "array of objects";
    case Kind::kJson:
      return "JSON";
  }
  return "?";
}

std::string MarkdownCell(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::string MarkdownFields(const Schema& s, Target target, const std::string& prefix) {
  std::string md;
  for (const Field& f : s.fields) {
    if (!(f.targets & target)) continue;
    std::string type = KindName(f.kind);
    if (f.nullable) type += " or null";
    std::string text = f.description;
    if (!f.enum_values.empty()) {
      text += " One of:";
      for (std::size_t i = 0; i < f.enum_values.size(); ++i)
        text += std::string(i ? ", " : " ") + "`" + f.enum_values[i] + "`";
      text += ".";
    }
    md += "| `" + prefix + f.key + "` | " + type + " | " +
          (f.unit == kChannelUnit ? std::string("channel unit") : f.unit) + " | " +
          MarkdownCell(text) + " |\n";
    if (f.object)
      md += MarkdownFields(*f.object, target,
                           prefix + f.key + (f.kind == Kind::kObjects ? "[]." : "."));
  }
  return md;
}

}  // namespace roughvib::output
