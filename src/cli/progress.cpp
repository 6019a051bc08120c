#include "cli/progress.h"

#include <unistd.h>

#include <cmath>
#include <memory>

#include "common/format.h"
#include "common/text.h"

namespace roughvib::cli {

void TerminalProgress::Update(std::string_view task, double done, double total,
                              std::string_view detail) {
  std::lock_guard<std::mutex> lock(mu_);
  const auto now = Clock::now();
  auto it = started_.find(task);
  if (it == started_.end()) it = started_.emplace(std::string(task), now).first;
  // At most ten redraws a second, and always the last one (done == total).
  if (done < total && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  const double elapsed = std::chrono::duration<double>(now - it->second).count();
  const double frac = total > 0 ? std::clamp(done / total, 0.0, 1.0) : 0.0;
  std::string line =
      "\r" + std::string(task) + ": " + FormatNumber(std::floor(100 * frac), 3) + "%";
  // The detail names a file or channel: escaped and cut (common/text.h), the line stays one.
  if (!detail.empty()) line += "  " + PrintableName(detail);
  if (frac > 0 && frac < 1 && elapsed > 1)
    line += ", ETA " + FormatNumber(elapsed / frac * (1 - frac), 2) + " s";
  err_ << line << "   " << std::flush;
  line_open_ = true;
}

void TerminalProgress::Note(std::string_view task, std::string_view line) {
  std::lock_guard<std::mutex> lock(mu_);
  if (line_open_) err_ << "\n";
  line_open_ = false;
  err_ << task << ": " << PrintableMessage(line) << "\n" << std::flush;
}

void TerminalProgress::Done(std::string_view task) {
  std::lock_guard<std::mutex> lock(mu_);
  if (line_open_) err_ << "\n" << std::flush;
  line_open_ = false;
  if (auto it = started_.find(task); it != started_.end()) started_.erase(it);
}

std::unique_ptr<TerminalProgress> ProgressFor(const Streams& io, bool wanted) {
  if (!wanted || ::isatty(2) == 0) return nullptr;
  return std::make_unique<TerminalProgress>(*io.err);
}

}  // namespace roughvib::cli
