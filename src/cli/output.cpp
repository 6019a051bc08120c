#include "cli/output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "common/text.h"

namespace roughvib::cli {

std::optional<double> ParseFinite(const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used != text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

// CLI11 validators: return "" when the value is accepted, else the message (CLI11 prefixes the
// option's name).
std::string MustBePositive(std::string& text) {
  const auto v = ParseFinite(text);
  if (!v) return "must be a finite number, got " + text;
  return *v > 0 ? std::string() : "must be > 0, got " + text;
}

std::string MustBeNonNegative(std::string& text) {
  const auto v = ParseFinite(text);
  if (!v) return "must be a finite number, got " + text;
  return *v >= 0 ? std::string() : "must be >= 0, got " + text;
}

Table::Table(std::vector<std::string> headers, std::vector<Align> align)
    : headers_(std::move(headers)), align_(std::move(align)) {
  align_.resize(headers_.size(), Align::kLeft);
}

void Table::AddRow(std::vector<std::string> cells) {
  cells.resize(headers_.size());
  // Cells show names from the user's files: controls and bidi overrides escaped, cut to
  // kNameDisplayChars (common/text.h), so that no cell acts on the terminal or floods it.
  for (auto& c : cells) c = PrintableName(c);
  rows_.push_back(std::move(cells));
}

void Table::Print(std::ostream& os) const {
  std::vector<size_t> width(headers_.size());
  for (size_t c = 0; c < headers_.size(); ++c) {
    width[c] = headers_[c].size();
    for (const auto& r : rows_) width[c] = std::max(width[c], r[c].size());
  }
  auto line = [&](const std::vector<std::string>& cells) {
    std::string s;
    for (size_t c = 0; c < cells.size(); ++c) {
      const size_t pad = width[c] - cells[c].size();
      if (c) s += "  ";
      if (align_[c] == Align::kRight)
        s += std::string(pad, ' ') + cells[c];
      else
        s += cells[c] + (c + 1 < cells.size() ? std::string(pad, ' ') : "");
    }
    while (!s.empty() && s.back() == ' ') s.pop_back();
    os << s << "\n";
  };
  line(headers_);
  std::vector<std::string> rule;
  for (size_t c = 0; c < headers_.size(); ++c) rule.push_back(std::string(width[c], '-'));
  line(rule);
  for (const auto& r : rows_) line(r);
}

std::string Percent(double ours, double ref) {
  if (ref == 0) return "-";
  const double d = 100.0 * (ours - ref) / std::fabs(ref);
  return (std::signbit(d) ? "" : "+") + FormatFixed(d, 2) + "%";  // printf's %+.2f%%
}

}  // namespace roughvib::cli
