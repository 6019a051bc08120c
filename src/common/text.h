// User-provided text (file, channel, campaign and series names, metadata strings, messages that
// quote them) made safe for the places roughvib shows it: the one rule for the terminal, the
// report and the CSVs. summary.json and results.h5 keep the exact text (their encoders escape
// it), bounded by CutUtf8.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>

namespace roughvib {

// What PrintableText keeps and how long its result may be.
struct PrintableOptions {
  // true: '\n' stays a line break (multi-line text such as a fit's brief report); false: it is
  // written "\n", so that the text stays on one line. A final '\n' is dropped either way.
  bool keep_newlines = false;
  // Longest result in characters (code points; an escape such as "\x1b" counts its 4), the
  // ellipsis "…" included; 0: no limit. A cut never splits an escape or a UTF-8 sequence.
  std::size_t max_chars = 0;
};

// `text` as valid UTF-8 that a terminal or a browser shows as written, without acting on it:
//  - C0 controls and DEL as "\n", "\r", "\t" or "\xHH" (ESC "\x1b", BEL "\x07", NUL "\x00");
//  - C1 controls (U+0080-U+009F, NEL among them) and bytes that are not valid UTF-8 as "\xHH"
//    for each byte;
//  - line and paragraph separators (U+2028, U+2029) and the bidirectional controls that reorder
//    what follows them (U+061C, U+200E, U+200F, U+202A-U+202E, U+2066-U+2069) as "\uHHHH",
//    so "report\u202egpj.exe" shows where the override was instead of reversing the name.
// Everything else, other scripts and symbols included, is kept. A backslash is not doubled:
// the result is for reading, not for parsing back.
std::string PrintableText(std::string_view text, const PrintableOptions& options = {});

// Names on the terminal, the report and the CSVs are cut to this many characters with an
// ellipsis: a 50 MB campaign name must not be repeated into every line that names it.
inline constexpr std::size_t kNameDisplayChars = 200;

// PrintableText on one line, cut to kNameDisplayChars: a file, channel, campaign or series name
// as the terminal and report.html show it.
std::string PrintableName(std::string_view name);

// Messages and warnings (which quote names) on the terminal and the report are cut to this many
// characters: readable, and bounded when a name they quote is huge. summary.json keeps them whole.
inline constexpr std::size_t kMessageDisplayChars = 2000;

// PrintableText on one line, cut to kMessageDisplayChars.
std::string PrintableMessage(std::string_view message);

// Names the machine outputs (summary.json, results.h5) keep are at most this many bytes: a
// campaign name over it is cut when the manifest is read, with a warning (campaign/manifest.cpp).
inline constexpr std::size_t kMaxStoredNameBytes = 4096;

// The first bytes of `text`, at most `max_bytes`, cut back to a whole UTF-8 sequence (an
// invalid byte counts as one); `text` itself when it fits. For the machine outputs' bound.
std::string_view CutUtf8(std::string_view text, std::size_t max_bytes);

// A text cell of a CSV roughvib writes (names, labels, units, notes; never a number):
//  - PrintableText on one line, cut to `max_chars` (a name's kNameDisplayChars; 0: not cut);
//  - OWASP's advice against formula injection: a cell starting with '=', '+', '-', '@', TAB or
//    CR (a formula when a spreadsheet opens the file) gets a leading single quote, and so does
//    one where single quotes come before one of those ("'=x" is written "''=x"), so that
//    CsvTextValue gives back exactly what was written; such a cell is always quoted;
//  - RFC 4180 quoting when the cell holds a comma, a double quote or a line break.
// Numeric cells (FormatNumber's "-0.5") are written without it and stay numbers.
std::string CsvTextCell(std::string_view text, std::size_t max_chars = kNameDisplayChars);

// The value of a text cell CsvTextCell wrote, quotes already removed by the CSV reader: one
// leading single quote taken off when single quotes and then a formula character follow it.
std::string CsvTextValue(std::string_view cell);

}  // namespace roughvib
