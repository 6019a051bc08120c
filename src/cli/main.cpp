#include <malloc.h>
#include <signal.h>
#include <unistd.h>

#include <cstring>
#include <iostream>

#include "cli/cli.h"
#include "io/atomic_file.h"

namespace {

void Say(const char* text) {
  ssize_t ignored = ::write(STDERR_FILENO, text, std::strlen(text));
  (void)ignored;
}

// SIGINT / SIGTERM: remove the temporaries of outputs being written, say what the outputs are
// now, and die of the signal as the shell expects. Before analyze's one switch (and for every
// single-file output: each is only ever replaced by a rename) the outputs are unchanged; after
// it the new set is complete. During the switch (a few system calls) the signal is deferred and
// raised again when it is done (io::DeferSignalDuringSwitch). Async-signal-safe: atomics,
// unlink/getdents64/rmdir, write, signal, raise.
void OnTerminate(int sig) {
  if (roughvib::io::DeferSignalDuringSwitch(sig)) return;
  roughvib::io::RemoveLiveTemporaries();
  Say(sig == SIGINT ? "\nroughvib: interrupted (SIGINT); " : "roughvib: terminated (SIGTERM); ");
  if (const char* folder = roughvib::io::CommittedOutputFolder()) {
    Say("the new outputs were already switched into place: new outputs complete in ");
    Say(folder);
    Say("\n");
  } else {
    Say("temporary files removed, outputs unchanged\n");
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

}  // namespace

int main(int argc, char** argv) {
  // Allocator policy, the process's to choose (libraries leave it alone). A record and its
  // spectra are arrays of tens of MB, allocated and freed once per record. glibc serves every
  // block above its mmap threshold (at most 32 MiB, and always from worker threads' arenas) by a
  // fresh mmap and unmaps it on free, so each record's arrays fault in again page by page, zeroed
  // by the kernel: 40% of `analyze`'s time on one-minute 100 kHz records on this 2-core VM (23.5 s
  // -> 14.5 s for 20 records, peak RSS 581 -> 612 MB). Serve large blocks from the heap (glibc
  // still falls back to mmap when the heap cannot grow) and keep up to 1 GiB of freed memory at
  // its top for the next record; the process exits after one job.
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  struct sigaction sa {};
  sa.sa_handler = OnTerminate;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM}) ::sigaction(sig, &sa, nullptr);
  // A file-size limit (ulimit -f) reached while writing: without this the kernel kills the
  // process with SIGXFSZ (a core dump, no message); ignored, write(2) fails with EFBIG and the
  // writer says "File too large (the file size limit, ulimit -f, was reached)", exit 2, the old
  // output intact (io.full_disk).
  ::signal(SIGXFSZ, SIG_IGN);
  // FFTW's planner remembered between runs (cli.h): 6-12 ms per process otherwise, more than a
  // short simulation's engine time.
  const roughvib::cli::FftWisdom wisdom = roughvib::cli::LoadFftWisdom();
  const int code = roughvib::cli::Run(argc, argv, std::cout, std::cerr);
  roughvib::cli::SaveFftWisdom(wisdom);
  return code;
}
