#include "common/text.h"

#include <string>

#include <gtest/gtest.h>

namespace roughvib {
namespace {

// Issue 34 item 7: a hostile name must not act on the terminal or reorder the report.
TEST(PrintableText, EscapesC0ControlsAndDel) {
  EXPECT_EQ(PrintableText("a\x1b[31mred\a"), "a\\x1b[31mred\\x07");
  EXPECT_EQ(PrintableText(std::string("nul\0here", 8)), "nul\\x00here");
  EXPECT_EQ(PrintableText("tab\there\r\nnext"), "tab\\there\\r\\nnext");
  EXPECT_EQ(PrintableText("del\x7f"), "del\\x7f");
  EXPECT_EQ(PrintableText("one line\n"), "one line");  // a final newline is dropped
}

TEST(PrintableText, KeepsNewlinesWhenAsked) {
  EXPECT_EQ(PrintableText("a\nb\x1b\n", {.keep_newlines = true}), "a\nb\\x1b");
}

TEST(PrintableText, EscapesC1ControlsAndInvalidUtf8ByteByByte) {
  EXPECT_EQ(PrintableText("x\xc2\x85y"), "x\\xc2\\x85y");  // NEL, U+0085
  EXPECT_EQ(PrintableText("x\xc2\x9by"), "x\\xc2\\x9by");  // CSI, U+009B
  EXPECT_EQ(PrintableText("\xff\xfe"), "\\xff\\xfe");
  EXPECT_EQ(PrintableText("cut\xe2\x82"), "cut\\xe2\\x82");     // a truncated sequence
  EXPECT_EQ(PrintableText("\xc0\xaf"), "\\xc0\\xaf");           // overlong '/'
  EXPECT_EQ(PrintableText("\xed\xa0\x80"), "\\xed\\xa0\\x80");  // a surrogate, U+D800
}

TEST(PrintableText, EscapesBidiControlsAndSeparators) {
  // U+202E RIGHT-TO-LEFT OVERRIDE would show "report<RLO>gpj.exe" as "reportexe.jpg".
  EXPECT_EQ(PrintableText("report\u202egpj.exe"), "report\\u202egpj.exe");
  for (const char* cp : {"\u202a", "\u202b", "\u202c", "\u202d", "\u2066", "\u2067", "\u2068",
                         "\u2069", "\u200e", "\u200f", "\u061c", "\u2028", "\u2029"}) {
    const std::string out = PrintableText(cp);
    EXPECT_EQ(out.substr(0, 2), "\\u") << out;
    EXPECT_EQ(out.size(), 6u) << out;
  }
  EXPECT_EQ(PrintableText("\u2066"), "\\u2066");
  EXPECT_EQ(PrintableText("\u061c"), "\\u061c");
}

TEST(PrintableText, KeepsOtherScriptsAndSymbols) {
  const std::string text = "Pr\u00fcfstand \u00b5m \u65e5\u672c \U0001F600 \u05e2\u05d1 \u2026";
  EXPECT_EQ(PrintableText(text), text);
  EXPECT_EQ(PrintableText("C:\\data\\run"), "C:\\data\\run");  // backslashes as they are
}

TEST(PrintableText, CutsToMaxCharsWithAnEllipsisNeverInsideAnEscape) {
  EXPECT_EQ(PrintableText("abcdef", {.max_chars = 6}), "abcdef");  // fits: not cut
  EXPECT_EQ(PrintableText("abcdefg", {.max_chars = 6}), "abcde\u2026");
  // "ab\x1b" would need 6 characters; the escape is not split: "ab" and the ellipsis.
  EXPECT_EQ(PrintableText("ab\x1b"
                          "cdef",
                          {.max_chars = 6}),
            "ab\u2026");
  // Characters, not bytes: five 3-byte CJK code points then the ellipsis.
  EXPECT_EQ(PrintableText("\u65e5\u65e5\u65e5\u65e5\u65e5\u65e5\u65e5", {.max_chars = 6}),
            "\u65e5\u65e5\u65e5\u65e5\u65e5\u2026");
}

TEST(PrintableName, BoundsAHugeName) {
  const std::string huge(5'000'000, 'N');
  const std::string shown = PrintableName(huge);
  EXPECT_EQ(shown, std::string(kNameDisplayChars - 1, 'N') + "\u2026");
  EXPECT_LE(PrintableMessage(huge).size(), kMessageDisplayChars + 2);
}

TEST(CutUtf8, CutsAtASequenceBoundary) {
  EXPECT_EQ(CutUtf8("abc", 5), "abc");
  EXPECT_EQ(CutUtf8("abcdef", 3), "abc");
  // "a" then U+65E5 (3 bytes): a cut at 2 or 3 bytes keeps "a" only.
  EXPECT_EQ(CutUtf8("a\u65e5b", 2), "a");
  EXPECT_EQ(CutUtf8("a\u65e5b", 3), "a");
  EXPECT_EQ(CutUtf8("a\u65e5b", 4), "a\u65e5");
}

// Issue 34 item 9: CSV cells that a spreadsheet would run as formulas (OWASP, CSV injection).
TEST(CsvTextCell, GuardsFormulaStartsAndQuotes) {
  EXPECT_EQ(CsvTextCell("=HYPERLINK(\"http://x\")"), "\"'=HYPERLINK(\"\"http://x\"\")\"");
  EXPECT_EQ(CsvTextCell("+1"), "\"'+1\"");
  EXPECT_EQ(CsvTextCell("-cmd"), "\"'-cmd\"");
  EXPECT_EQ(CsvTextCell("@SUM(A1)"), "\"'@SUM(A1)\"");
  EXPECT_EQ(CsvTextCell("'=x"), "\"''=x\"");           // quotes before a formula: one more
  EXPECT_EQ(CsvTextCell("rec-01.csv"), "rec-01.csv");  // '-' inside is harmless
  EXPECT_EQ(CsvTextCell("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvTextCell("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvTextCell("it's"), "it's");
  // TAB and CR become visible escapes first (one line): no formula start is left.
  EXPECT_EQ(CsvTextCell("\t=1"), "\\t=1");
  EXPECT_EQ(CsvTextCell("\x1b[31m"), "\\x1b[31m");
  EXPECT_EQ(CsvTextCell(std::string(300, 'n')), std::string(kNameDisplayChars - 1, 'n') + "\u2026");
  EXPECT_EQ(CsvTextCell(std::string(300, 'n'), 0), std::string(300, 'n'));
}

TEST(CsvTextValue, UndoesTheGuardOnly) {
  for (const std::string s :
       {"=x", "+1", "-a", "@b", "'=x", "''@y", "plain", "'quoted'", "'", ""}) {
    std::string cell = CsvTextCell(s);
    if (cell.size() >= 2 && cell.front() == '"') cell = cell.substr(1, cell.size() - 2);
    EXPECT_EQ(CsvTextValue(cell), s) << cell;
  }
  EXPECT_EQ(CsvTextValue("'plain"), "'plain");  // a quote before no formula stays
}

}  // namespace
}  // namespace roughvib
