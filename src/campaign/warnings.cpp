// Warnings grouped for the reader (warnings.h): one line per warning that repeats per record.
#include "campaign/warnings.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

namespace roughvib::campaign {
namespace {

// Characters of a file name that continue a word (so "rec-1.csv" is not found in "rec-1.csv2").
bool IsNameChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
}

// Where `name` occurs in `s` from `from` on as a whole name: not preceded by a name character,
// '/' or '.', not followed by a name character nor by a '.' that continues the name
// ("rec.csv" in "rec.csv.bak"); npos when nowhere.
std::size_t FindName(const std::string& s, const std::string& name, std::size_t from = 0) {
  if (name.empty()) return std::string::npos;
  for (std::size_t at = s.find(name, from); at != std::string::npos; at = s.find(name, at + 1)) {
    const char before = at ? s[at - 1] : ' ';
    const std::size_t end = at + name.size();
    const char after = end < s.size() ? s[end] : ' ';
    const bool continues =
        IsNameChar(after) || (after == '.' && end + 1 < s.size() && IsNameChar(s[end + 1]));
    if (!IsNameChar(before) && before != '/' && before != '.' && !continues) return at;
  }
  return std::string::npos;
}

// The names a warning may give a recording, longest first (a path before the file it ends in).
std::vector<std::string> Aliases(const RecordWarnings& r) {
  std::vector<std::string> a = {r.file, r.path, std::filesystem::path(r.path).filename().string()};
  a.erase(std::remove(a.begin(), a.end(), std::string()), a.end());
  std::sort(a.begin(), a.end(),
            [](const std::string& x, const std::string& y) { return x.size() > y.size(); });
  a.erase(std::unique(a.begin(), a.end()), a.end());
  return a;
}

// Which recordings a campaign warning names (FindName's rule for each of their aliases), found by
// looking up every substring that starts and ends where FindName accepts a name and has the length
// of some alias: work per warning in its length times the number of distinct alias lengths, not in
// the number of recordings.
class NameIndex {
 public:
  explicit NameIndex(const std::vector<std::vector<std::string>>& aliases) {
    for (std::size_t i = 0; i < aliases.size(); ++i)
      for (const auto& a : aliases[i]) {
        auto& of = records_[a];
        if (of.empty() || of.back() != i) of.push_back(i);
        lengths_.push_back(a.size());
      }
    std::sort(lengths_.begin(), lengths_.end());
    lengths_.erase(std::unique(lengths_.begin(), lengths_.end()), lengths_.end());
  }
  // The recording `text` names when it names exactly one, else `none` (none or several).
  std::size_t OnlyOne(const std::string& text, std::size_t none) const {
    std::size_t named = none;
    const std::string_view t(text);
    for (std::size_t at = 0; at < t.size(); ++at) {
      const char before = at ? t[at - 1] : ' ';
      if (IsNameChar(before) || before == '/' || before == '.') continue;
      for (std::size_t len : lengths_) {
        const std::size_t end = at + len;
        if (end > t.size()) break;
        const char after = end < t.size() ? t[end] : ' ';
        if (IsNameChar(after) || (after == '.' && end + 1 < t.size() && IsNameChar(t[end + 1])))
          continue;
        const auto it = records_.find(t.substr(at, len));
        if (it == records_.end()) continue;
        for (std::size_t i : it->second) {
          if (named != none && named != i) return none;  // a second recording
          named = i;
        }
      }
    }
    return named;
  }

 private:
  std::unordered_map<std::string_view, std::vector<std::size_t>> records_;  // alias -> recordings
  std::vector<std::size_t> lengths_;  // of the aliases, distinct, ascending
};

// `text` without the recording's name: "NAME: " (or "NAME" at the end) taken out, "NAME"
// elsewhere written "the recording".
std::string WithoutName(std::string text, const std::vector<std::string>& aliases) {
  for (const auto& n : aliases)
    for (std::size_t at = FindName(text, n); at != std::string::npos; at = FindName(text, n, at)) {
      std::size_t len = n.size();
      std::string by;
      if (text.compare(at + len, 2, ": ") == 0)
        len += 2;
      else if (at + len < text.size())
        by = "the recording";
      text.replace(at, len, by);
      at += by.size();
    }
  return text;
}

// `text` cut into words and numbers: pieces[0] number pieces[1] number ... pieces[n].
struct Shape {
  std::vector<std::string> words, numbers;  // words.size() == numbers.size() + 1
  std::string Key() const {
    std::string k;
    for (const auto& w : words) k += w + '\x1f';  // a character no warning holds
    return k;
  }
};

Shape ShapeOf(const std::string& s) {
  Shape sh;
  std::string word;
  std::size_t i = 0;
  auto digit = [&](std::size_t k) {
    return k < s.size() && std::isdigit(static_cast<unsigned char>(s[k]));
  };
  while (i < s.size()) {
    const bool starts =
        digit(i) && (i == 0 || !(std::isalnum(static_cast<unsigned char>(s[i - 1])) ||
                                 s[i - 1] == '_' || s[i - 1] == '.'));
    if (!starts) {
      word += s[i++];
      continue;
    }
    std::size_t j = i;
    while (digit(j)) ++j;
    if (j < s.size() && s[j] == '.' && digit(j + 1))
      for (++j; digit(j);) ++j;
    if (j < s.size() && (s[j] == 'e' || s[j] == 'E')) {
      std::size_t k = j + 1;
      if (k < s.size() && (s[k] == '+' || s[k] == '-')) ++k;
      if (digit(k)) {
        j = k;
        while (digit(j)) ++j;
      }
    }
    sh.words.push_back(word), word.clear();
    sh.numbers.push_back(s.substr(i, j - i));
    i = j;
  }
  sh.words.push_back(word);
  return sh;
}

// A group as it is being gathered: each number slot's values as written.
struct Gathering {
  WarningGroup group;
  Shape shape;
  std::vector<std::vector<std::string>> values;  // per number slot
};

// The slot's values as one: the value when all agree, else "smallest to largest".
std::string Merged(const std::vector<std::string>& v) {
  if (std::all_of(v.begin(), v.end(), [&](const std::string& x) { return x == v.front(); }))
    return v.front();
  auto less = [](const std::string& a, const std::string& b) {
    return std::strtod(a.c_str(), nullptr) < std::strtod(b.c_str(), nullptr);
  };
  return *std::min_element(v.begin(), v.end(), less) + " to " +
         *std::max_element(v.begin(), v.end(), less);
}

}  // namespace

std::vector<WarningGroup> GroupWarnings(const std::vector<std::string>& campaign_warnings,
                                        const std::vector<RecordWarnings>& records) {
  std::vector<std::vector<std::string>> aliases;
  for (const auto& r : records) aliases.push_back(Aliases(r));
  const NameIndex names(aliases);
  // A recording's file as the groups list it: by the first recording of that name.
  std::unordered_map<std::string, std::size_t> first_of;
  for (std::size_t i = 0; i < records.size(); ++i) first_of.emplace(records[i].file, i);
  std::vector<Gathering> groups;
  std::vector<std::unordered_set<std::size_t>> listed;  // per group: first_of of its recordings
  std::map<std::string, std::size_t> index;             // key -> groups
  // `record`: the recording the warning is about (records.size(): none).
  auto add = [&](const std::string& w, std::size_t record) {
    const bool of_record = record < records.size();
    const Shape sh = ShapeOf(of_record ? WithoutName(w, aliases[record]) : w);
    const std::string key = of_record ? "r" + sh.Key() : "c" + w;
    auto [it, fresh] = index.emplace(key, groups.size());
    if (fresh) {
      groups.push_back(
          {WarningGroup{}, sh, std::vector<std::vector<std::string>>(sh.numbers.size())});
      groups.back().group.first = w;
      listed.emplace_back();
    }
    Gathering& g = groups[it->second];
    ++g.group.count;
    g.group.all_as_first = g.group.all_as_first && w == g.group.first;
    for (std::size_t k = 0; k < sh.numbers.size(); ++k) g.values[k].push_back(sh.numbers[k]);
    if (of_record) listed[it->second].insert(first_of.at(records[record].file));
  };
  for (std::size_t i = 0; i < records.size(); ++i)
    for (const auto& w : records[i].warnings) add(w, i);
  for (const auto& w : campaign_warnings) add(w, names.OnlyOne(w, records.size()));
  std::vector<WarningGroup> out;
  for (std::size_t n = 0; n < groups.size(); ++n) {
    Gathering& g = groups[n];
    std::string text = g.shape.words.front();
    for (std::size_t k = 0; k < g.values.size(); ++k)
      text += Merged(g.values[k]) + g.shape.words[k + 1];
    g.group.text = text;
    // Campaign order of the recordings (a campaign warning may have come before a record's).
    std::vector<std::size_t> ordered(listed[n].begin(), listed[n].end());
    std::sort(ordered.begin(), ordered.end());
    for (std::size_t i : ordered) g.group.records.push_back(records[i].file);
    out.push_back(std::move(g.group));
  }
  return out;
}

std::string WarningLine(const WarningGroup& g, std::size_t total_records, std::size_t listed) {
  if (g.all_as_first) return g.first;
  if (g.records.empty()) return g.text;
  if (g.records.size() == 1) return g.records.front() + ": " + g.text;
  std::string names;
  for (std::size_t i = 0; i < g.records.size() && i < listed; ++i)
    names += (i ? ", " : "") + g.records[i];
  if (g.records.size() > listed) names += ", ...";
  return "in " + std::to_string(g.records.size()) + " of " + std::to_string(total_records) +
         " recordings (" + names + "): " + g.text;
}

std::vector<std::string> CampaignWarningLines(const CampaignResult& R) {
  std::vector<RecordWarnings> records;
  for (const auto& r : R.records) records.push_back({r.file, r.path, r.warnings});
  std::vector<std::string> lines;
  for (const auto& g : GroupWarnings(R.warnings, records))
    lines.push_back(WarningLine(g, R.records.size()));
  return lines;
}

}  // namespace roughvib::campaign
