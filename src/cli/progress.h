// The terminal side of common/progress.h: one line redrawn on stderr ("\rsimulate:  42%  1234
// impacts, ETA 3 s"), notes as their own lines; nothing at all when stderr is not a terminal
// (logs and pipes stay clean).
#pragma once
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <ostream>
#include <string>

#include "cli/commands.h"
#include "common/progress.h"

namespace roughvib::cli {

class TerminalProgress final : public Progress {
 public:
  explicit TerminalProgress(std::ostream& err) : err_(err) {}
  void Update(std::string_view task, double done, double total, std::string_view detail) override;
  void Note(std::string_view task, std::string_view line) override;
  void Done(std::string_view task) override;

 private:
  using Clock = std::chrono::steady_clock;
  std::ostream& err_;
  std::mutex mu_;
  std::map<std::string, Clock::time_point, std::less<>> started_;
  Clock::time_point last_draw_{};
  bool line_open_ = false;  // a redrawn line is on the terminal, not yet ended
};

// What a command passes to the libraries (`.get()`): a TerminalProgress on io.err when `wanted`
// and stderr is a terminal, else null (silence). The command holds it for its run.
std::unique_ptr<TerminalProgress> ProgressFor(const Streams& io, bool wanted = true);

}  // namespace roughvib::cli
