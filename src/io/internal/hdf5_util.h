// HDF5 helpers shared by the record reader/validator (hdf5_record.cpp) and the result-file tree
// and channel stream (hdf5_tree.cpp). Internal to roughvib_io; callers silence HDF5's error
// printing (H5Eset_auto2) before using them.
#pragma once
#include <hdf5.h>

#include <cstdint>

#include "io/internal/hdf5_precheck.h"

#include <optional>
#include <string>
#include <vector>

#include "io/internal/hdf5_id.h"

namespace roughvib::io::internal {

// Variable-length UTF-8 string type (what roughvib writes for every string).
Hdf5Id Utf8StringType();

// The string in attribute (`is_attr`) or dataset `obj`, of any string type (variable or fixed
// length); nullopt when it is not a string or cannot be read.
std::optional<std::string> ReadString(hid_t obj, bool is_attr);

// The string attribute `name` of `obj`; nullopt when absent, not a string or unreadable.
std::optional<std::string> AttrString(hid_t obj, const char* name);

// What stands between libhdf5 and a file a user hands roughvib (issue 17); call it before the
// library opens the file:
//  1. the global heap pre-check (hdf5_precheck.h), without the library;
//  2. ProbeHdf5Structure below: the library reads the file's whole structure in a child process,
//     so that a crash or an endless loop of it on damaged metadata is an Error naming the file;
//  3. the heap pre-check's suspects settled by the library: a suspect inside a dataset's raw data
//     (contiguous storage or a chunk, of a type without variable-length parts) is that dataset's
//     data, not a reference; any other is a damaged reference, and roughvib::Error is thrown with
//     its offset before any string is read.
// `data` (optional) is the file's bytes already in memory (MAT v7.3); `path` is the file, named
// in messages. A file found sound is not probed again while unchanged.
void CheckHdf5BeforeReading(const std::string& path);
void CheckHdf5BeforeReading(const unsigned char* data, std::size_t size, const std::string& path);

// Runs `probe` (default: roughvib-hdf5-probe beside the running executable, src/io/probe/; or
// $ROUGHVIB_HDF5_PROBE) on `path` with its output discarded and waits at most `timeout_s`. Its
// normal ends (0: read through; 3: the library reported an error, which the caller's own
// reading will name) return; a signal, a sanitizer's exit or no end within the time throws
// roughvib::Error: "PATH: the HDF5 library crashed (signal 11) reading this file's structure:
// the file is damaged". Without a probe executable it returns (the check is skipped).
// The default time: 5 s, 70 times the longest sound file among the peers' (matio's v7.3 test
// cases, 31,641 variables: 68 ms); a mutant of a shipped record looped the probe's walk for ever.
void ProbeHdf5Structure(const std::string& path, std::string probe = "", double timeout_s = 5);

// Refuses a dataset whose dataspace declares more elements than the file can hold for it
// (a damaged extent once asked for 1.6e14 samples: std::bad_alloc): `n` elements of the
// dataset's type must fit in its stored bytes (H5Dget_storage_size) times deflate's largest
// ratio, 1032:1, plus a chunk's slack. Throws roughvib::Error naming `where`, both sizes.
void CheckDeclaredExtent(hid_t dataset, std::uint64_t n, const std::string& where);

// Names of the links in `group`, in name order.
std::vector<std::string> Members(hid_t group);

}  // namespace roughvib::io::internal
