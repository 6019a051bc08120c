// What the line-based text readers (LVM, UFF58) share: the text, a line reader over it, the
// source name for messages, the options and the record being built. Internal to roughvib_io.
#pragma once
#include <string>
#include <string_view>
#include <utility>

#include "common/errors.h"
#include "io/format.h"
#include "io/internal/text.h"

namespace roughvib::io::internal {

class TextReader {
 protected:
  // `text` and `options` must outlive the reader; the record names `source` and `format`.
  TextReader(std::string_view text, std::string source, const ImportOptions& options,
             const char* format)
      : text_(text), lines_(text), source_(std::move(source)), options_(options) {
    record_.source_file = source_;
    record_.source_format = format;
  }

  // Throws roughvib::Error "<source>:<line>: <what>", the line being the one read last.
  [[noreturn]] void Fail(const std::string& what) const {
    throw Error(source_ + ":" + std::to_string(lines_.line_number()) + ": " + what);
  }

  std::string_view text_;
  LineReader lines_;
  std::string source_;
  const ImportOptions& options_;
  Record record_;
};

}  // namespace roughvib::io::internal
