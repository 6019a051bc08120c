#include "io/internal/text.h"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "common/errors.h"

namespace roughvib::io::internal {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

bool ParseDouble(std::string_view field, bool decimal_comma, double* out) {
  if (!decimal_comma && !field.empty()) {  // fast path: a bare number
    const auto r = std::from_chars(field.data(), field.data() + field.size(), *out);
    if (r.ec == std::errc() && r.ptr == field.data() + field.size()) return true;
  }
  field = Trim(field);
  if (field.size() >= 2 && field.front() == '"' && field.back() == '"')
    field = Trim(field.substr(1, field.size() - 2));
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  if (field.empty()) return false;
  if (decimal_comma) {
    char buf[64];
    if (field.size() >= sizeof buf) return false;
    for (std::size_t i = 0; i < field.size(); ++i) {
      if (field[i] == '.') return false;  // a point is not a decimal mark here
      buf[i] = field[i] == ',' ? '.' : field[i];
    }
    const auto r = std::from_chars(buf, buf + field.size(), *out);
    return r.ec == std::errc() && r.ptr == buf + field.size();
  }
  const auto r = std::from_chars(field.data(), field.data() + field.size(), *out);
  return r.ec == std::errc() && r.ptr == field.data() + field.size();
}

double PrintedHalfUlp(std::string_view field) {
  field = Trim(field);
  int exponent = 0;
  std::size_t e = field.find_first_of("eE");
  if (e != std::string_view::npos) {
    std::string_view ex = field.substr(e + 1);
    if (!ex.empty() && ex.front() == '+') ex.remove_prefix(1);
    std::from_chars(ex.data(), ex.data() + ex.size(), exponent);
    field = field.substr(0, e);
  }
  const std::size_t dot = field.find_first_of(".,");
  const int decimals = dot == std::string_view::npos ? 0 : static_cast<int>(field.size() - dot - 1);
  static const double kHalfPow10[] = {0.5e-16, 0.5e-15, 0.5e-14, 0.5e-13, 0.5e-12, 0.5e-11, 0.5e-10,
                                      0.5e-9,  0.5e-8,  0.5e-7,  0.5e-6,  0.5e-5,  0.5e-4,  0.5e-3,
                                      0.5e-2,  0.5e-1,  0.5,     5.0,     50.0};
  const int place = exponent - decimals;
  if (place >= -16 && place <= 2) return kHalfPow10[place + 16];
  return 0.5 * std::pow(10.0, place);
}

void Split(std::string_view line, char sep, std::vector<std::string_view>* out) {
  out->clear();
  std::size_t start = 0;
  while (true) {
    const void* hit = std::memchr(line.data() + start, sep, line.size() - start);
    if (!hit) {
      out->push_back(line.substr(start));
      return;
    }
    const std::size_t at = static_cast<const char*>(hit) - line.data();
    out->push_back(line.substr(start, at - start));
    start = at + 1;
  }
}

void SplitBlanks(std::string_view line, std::vector<std::string_view>* out) {
  out->clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && !(line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    if (i > start) out->push_back(line.substr(start, i - start));
  }
}

namespace {
// Length of the well-formed UTF-8 sequence at s[i] (RFC 3629, the rule nlohmann::json applies:
// no overlong forms, no surrogates U+D800..DFFF, nothing above U+10FFFF); 0 if there is none.
std::size_t Utf8Sequence(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
  const unsigned char c = b(0);
  if (c < 0x80) return 1;
  const std::size_t len = c >= 0xC2 && c <= 0xDF   ? 2
                          : c >= 0xE0 && c <= 0xEF ? 3
                          : c >= 0xF0 && c <= 0xF4 ? 4
                                                   : 0;
  if (len == 0 || i + len > s.size()) return 0;
  for (std::size_t k = 1; k < len; ++k)
    if ((b(k) & 0xC0) != 0x80) return 0;
  if (c == 0xE0 && b(1) < 0xA0) return 0;   // overlong
  if (c == 0xED && b(1) >= 0xA0) return 0;  // surrogate
  if (c == 0xF0 && b(1) < 0x90) return 0;   // overlong
  if (c == 0xF4 && b(1) >= 0x90) return 0;  // above U+10FFFF
  return len;
}

bool ValidUtf8(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t len = Utf8Sequence(s, i);
    if (len == 0) return false;
    i += len;
  }
  return true;
}
}  // namespace

std::string ToUtf8(std::string_view s) {
  if (ValidUtf8(s)) return std::string(s);
  std::string out;
  out.reserve(s.size() + 8);
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x80) {
      out.push_back(ch);
    } else {
      out.push_back(static_cast<char>(0xC0 | (c >> 6)));
      out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
    }
  }
  return out;
}

std::string SanitizeUtf8(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t len = Utf8Sequence(s, i);
    if (len > 0 && s[i] != '\0') {
      out.append(s.substr(i, len));
      i += len;
    } else {
      if (s[i] != '\0') out += "\xEF\xBF\xBD";  // U+FFFD; NUL bytes are dropped
      ++i;
    }
  }
  return out;
}

bool LineReader::Next(std::string_view* line) {
  if (pos_ >= text_.size()) return false;
  const void* hit = std::memchr(text_.data() + pos_, '\n', text_.size() - pos_);
  const std::size_t end = hit ? static_cast<const char*>(hit) - text_.data() : text_.size();
  std::string_view l = text_.substr(pos_, end - pos_);
  if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
  *line = l;
  pos_ = hit ? end + 1 : text_.size();
  ++line_;
  return true;
}

std::string ReadFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": cannot open (" + std::strerror(errno) + ")");
  f.seekg(0, std::ios::end);
  const std::streamoff size = f.tellg();
  f.seekg(0);
  std::string data(static_cast<std::size_t>(size < 0 ? 0 : size), '\0');
  if (size > 0 && !f.read(data.data(), size)) throw Error(path + ": read failed");
  return data;
}

}  // namespace roughvib::io::internal
