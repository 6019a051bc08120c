#include "common/text.h"

#include <algorithm>

namespace roughvib {
namespace {

constexpr char kHex[] = "0123456789abcdef";
constexpr std::string_view kEllipsis = "\u2026";

// Length of the valid UTF-8 sequence at text[i] (RFC 3629: no overlong forms, no surrogates,
// nothing above U+10FFFF) and its code point; 0 when the byte starts none.
int Utf8Length(std::string_view text, std::size_t i, char32_t& cp) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(text[i + k]); };
  const unsigned char c = b(0);
  if (c < 0x80) {
    cp = c;
    return 1;
  }
  int len = 0;
  unsigned char lo = 0x80, hi = 0xbf;  // the allowed range of the second byte
  if (c >= 0xc2 && c <= 0xdf) {
    len = 2;
    cp = c & 0x1f;
  } else if (c >= 0xe0 && c <= 0xef) {
    len = 3;
    cp = c & 0x0f;
    if (c == 0xe0) lo = 0xa0;  // overlong
    if (c == 0xed) hi = 0x9f;  // surrogates
  } else if (c >= 0xf0 && c <= 0xf4) {
    len = 4;
    cp = c & 0x07;
    if (c == 0xf0) lo = 0x90;  // overlong
    if (c == 0xf4) hi = 0x8f;  // above U+10FFFF
  } else {
    return 0;
  }
  if (i + static_cast<std::size_t>(len) > text.size()) return 0;
  if (b(1) < lo || b(1) > hi) return 0;
  for (int k = 1; k < len; ++k) {
    if ((b(static_cast<std::size_t>(k)) >> 6) != 2) return 0;
    cp = (cp << 6) | (b(static_cast<std::size_t>(k)) & 0x3f);
  }
  return len;
}

// Code points that reorder or break the text around them: shown as "\uHHHH".
bool EscapedCodePoint(char32_t cp) {
  return cp == 0x061c || cp == 0x200e || cp == 0x200f || (cp >= 0x202a && cp <= 0x202e) ||
         (cp >= 0x2066 && cp <= 0x2069) || cp == 0x2028 || cp == 0x2029;
}

std::string ByteEscape(unsigned char c) {
  if (c == '\n') return "\\n";
  if (c == '\r') return "\\r";
  if (c == '\t') return "\\t";
  return std::string("\\x") + kHex[c >> 4] + kHex[c & 15];
}

bool FormulaStart(char c) {
  return c == '=' || c == '+' || c == '-' || c == '@' || c == '\t' || c == '\r';
}

// True when `s` is single quotes (none or more) and then a formula character.
bool LooksLikeFormula(std::string_view s) {
  const std::size_t k = s.find_first_not_of('\'');
  return k != std::string_view::npos && FormulaStart(s[k]);
}

}  // namespace

std::string PrintableText(std::string_view text, const PrintableOptions& options) {
  std::string out;
  out.reserve(options.max_chars ? std::min(text.size(), 4 * options.max_chars) : text.size());
  std::size_t chars = 0;  // code points in `out`
  std::size_t fits = 0;   // bytes of `out` that leave room for the ellipsis
  const std::size_t limit = options.max_chars;
  // Appends one piece (a code point or one escape) of `n` characters; false: the limit is hit,
  // `out` now ends in the ellipsis.
  const auto add = [&](std::string_view piece, std::size_t n) {
    if (limit && chars + n > limit) {
      out.resize(fits);
      out += kEllipsis;
      return false;
    }
    out += piece;
    chars += n;
    if (!limit || chars + 1 <= limit) fits = out.size();
    return true;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    char32_t cp = 0;
    const int len = Utf8Length(text, i, cp);
    bool ok = true;
    if (len == 0 || (cp >= 0x80 && cp < 0xa0)) {
      // Not UTF-8, or a C1 control: each byte of it as \xHH (the loop steps one byte).
      const std::size_t n = len == 0 ? 1 : static_cast<std::size_t>(len);
      for (std::size_t k = 0; k < n && ok; ++k) {
        const std::string e = ByteEscape(static_cast<unsigned char>(text[i + k]));
        ok = add(e, e.size());
      }
      i += n - 1;
    } else if (len > 1) {
      if (EscapedCodePoint(cp)) {
        std::string e = "\\u";
        for (int shift = 12; shift >= 0; shift -= 4) e += kHex[(cp >> shift) & 15];
        ok = add(e, e.size());
      } else {
        ok = add(text.substr(i, static_cast<std::size_t>(len)), 1);
      }
      i += static_cast<std::size_t>(len) - 1;
    } else if (c >= 0x20 && c != 0x7f) {
      ok = add(text.substr(i, 1), 1);
    } else if (c == '\n' && i + 1 == text.size()) {
      // a final newline is dropped
    } else if (c == '\n' && options.keep_newlines) {
      ok = add("\n", 1);
    } else {
      const std::string e = ByteEscape(c);
      ok = add(e, e.size());
    }
    if (!ok) break;
  }
  return out;
}

std::string PrintableName(std::string_view name) {
  return PrintableText(name, {.keep_newlines = false, .max_chars = kNameDisplayChars});
}

std::string PrintableMessage(std::string_view message) {
  return PrintableText(message, {.keep_newlines = false, .max_chars = kMessageDisplayChars});
}

std::string_view CutUtf8(std::string_view text, std::size_t max_bytes) {
  if (text.size() <= max_bytes) return text;
  std::size_t i = max_bytes;
  // Back to the start of the sequence text[i] continues (at most 3 bytes: a longer run of
  // continuation bytes is not UTF-8, cut anywhere).
  for (int k = 0; k < 3 && i > 0 && (static_cast<unsigned char>(text[i]) >> 6) == 2; ++k) --i;
  if ((static_cast<unsigned char>(text[i]) >> 6) == 2) i = max_bytes;
  return text.substr(0, i);
}

std::string CsvTextCell(std::string_view text, std::size_t max_chars) {
  std::string v = PrintableText(text, {.keep_newlines = false, .max_chars = max_chars});
  const bool formula = LooksLikeFormula(v);
  if (formula) v.insert(v.begin(), '\'');
  if (!formula && v.find_first_of(",\"\n\r") == std::string::npos) return v;
  std::string o = "\"";
  for (char ch : v) o += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return o + "\"";
}

std::string CsvTextValue(std::string_view cell) {
  if (cell.size() >= 2 && cell[0] == '\'' && LooksLikeFormula(cell.substr(1)))
    return std::string(cell.substr(1));
  return std::string(cell);
}

}  // namespace roughvib
