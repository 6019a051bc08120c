#include <malloc.h>
#include <signal.h>
#include <unistd.h>

#include <cstring>
#include <iostream>

#include "cli/cli.h"
#include "io/atomic_file.h"

namespace {

// SIGINT / SIGTERM: remove the temporaries of outputs being written (the outputs themselves are
// untouched: they are only ever replaced by a rename), say so, and die of the signal as the
// shell expects. Async-signal-safe: unlink, write, signal, raise.
void OnTerminate(int sig) {
  roughvib::io::RemoveLiveTemporaries();
  const char* msg =
      sig == SIGINT
          ? "\nroughvib: interrupted (SIGINT); temporary files removed, outputs unchanged\n"
          : "roughvib: terminated (SIGTERM); temporary files removed, outputs unchanged\n";
  ssize_t ignored = ::write(STDERR_FILENO, msg, std::strlen(msg));
  (void)ignored;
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
  // FFTW's planner remembered between runs (cli.h): 6-12 ms per process otherwise, more than a
  // short simulation's engine time.
  const roughvib::cli::FftWisdom wisdom = roughvib::cli::LoadFftWisdom();
  const int code = roughvib::cli::Run(argc, argv, std::cout, std::cerr);
  roughvib::cli::SaveFftWisdom(wisdom);
  return code;
}
