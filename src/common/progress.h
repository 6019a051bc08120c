// Progress of long work. Libraries report through this interface and never write to a terminal
// themselves; the command line draws it on stderr when stderr is a terminal and passes nothing
// (silence) otherwise. Implementations must be thread-safe: workers report from their threads.
#pragma once
#include <string_view>

namespace roughvib {

class Progress {
 public:
  virtual ~Progress() = default;
  // `task` ("simulate", "ensemble", "analyze") has done `done` of `total` units; `detail` says
  // of what ("1234 impacts", "3/8 realisations"). Called often: drawing must be cheap.
  virtual void Update(std::string_view task, double done, double total,
                      std::string_view detail) = 0;
  // A line worth keeping: a stage finished, a file read.
  virtual void Note(std::string_view task, std::string_view line) = 0;
  // `task` ended (successfully or not): a drawn bar gets its final newline.
  virtual void Done(std::string_view task) = 0;
};

// Reports to `sink` when it is not null; a null sink is silence. What library code holds.
class ProgressReporter {
 public:
  ProgressReporter(Progress* sink, std::string_view task) : sink_(sink), task_(task) {}
  ~ProgressReporter() {
    if (sink_) sink_->Done(task_);
  }
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;
  void Update(double done, double total, std::string_view detail = {}) const {
    if (sink_) sink_->Update(task_, done, total, detail);
  }
  void Note(std::string_view line) const {
    if (sink_) sink_->Note(task_, line);
  }
  bool active() const { return sink_ != nullptr; }

 private:
  Progress* sink_;
  std::string_view task_;
};

}  // namespace roughvib
