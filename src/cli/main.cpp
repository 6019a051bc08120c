#include <malloc.h>

#include <iostream>

#include "cli/cli.h"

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
  // FFTW's planner remembered between runs (cli.h): 6-12 ms per process otherwise, more than a
  // short simulation's engine time.
  const roughvib::cli::FftWisdom wisdom = roughvib::cli::LoadFftWisdom();
  const int code = roughvib::cli::Run(argc, argv, std::cout, std::cerr);
  roughvib::cli::SaveFftWisdom(wisdom);
  return code;
}
