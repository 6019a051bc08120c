// Helpers shared by the text readers (CSV, LVM, UFF): number parsing with std::from_chars,
// line iteration, encoding repair. Internal to roughvib_io.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace roughvib::io::internal {

std::string_view Trim(std::string_view s);

// Parses a whole field as a double (surrounding blanks, double quotes and a leading '+'
// allowed). With
// decimal_comma, ',' is the decimal mark. Returns false when the field is not a number;
// "nan"/"inf" parse (callers reject non-finite values with their location).
bool ParseDouble(std::string_view field, bool decimal_comma, double* out);

// Half of the last printed digit's place value ("0.001" -> 5e-4, "1.5E-5" -> 5e-7, "12" -> 0.5):
// the uncertainty a printed value carries. Used to judge time columns printed to few digits.
double PrintedHalfUlp(std::string_view field);

// Splits `line` at `sep` (no quoting); appends views into `out` after clearing it.
void Split(std::string_view line, char sep, std::vector<std::string_view>* out);
// Splits at runs of blanks/tabs, skipping empty fields.
void SplitBlanks(std::string_view line, std::vector<std::string_view>* out);

// Returns `s` unchanged when it is valid UTF-8, else decodes it as Latin-1 (cp1252 for the
// printable ASCII/Latin-1 range) into UTF-8. Rig files written on Windows carry "°" as 0xB0.
std::string ToUtf8(std::string_view s);

// Replaces invalid UTF-8 sequences by U+FFFD and drops NUL bytes, so that strings from binary
// files (TDMS, MDF, MAT, WAV, HDF5 attributes) never make a JSON output throw.
std::string SanitizeUtf8(std::string_view s);

// Iterates over lines of a buffer: strips "\n" and a preceding "\r"; tracks 1-based numbers.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  bool Next(std::string_view* line);
  std::size_t line_number() const { return line_; }  // of the line last returned
  std::size_t offset() const { return pos_; }        // byte offset just after it
  void Seek(std::size_t pos) { pos_ = pos; }
  void SetLine(std::size_t n) { line_ = n; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;
};

// Reads a whole file; throws roughvib::Error naming the path when it cannot be read.
std::string ReadFile(const std::string& path);

}  // namespace roughvib::io::internal
