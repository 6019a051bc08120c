// HDF5 helpers shared by the record reader/validator (hdf5_record.cpp) and the result-file tree
// and channel stream (hdf5_tree.cpp). Internal to roughvib_io; callers silence HDF5's error
// printing (H5Eset_auto2) before using them.
#pragma once
#include <hdf5.h>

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

// Names of the links in `group`, in name order.
std::vector<std::string> Members(hid_t group);

// Structural pre-check of the HDF5 file at `path` before the library reads it: every global
// heap collection (the "GCOL" blocks that hold variable-length strings, HDF5 file format spec
// III.E) lies inside the file and each object in it inside its collection. libhdf5 1.10 trusts
// these sizes and dies with SIGSEGV on a damaged one (issue 17's repro
// hdf5-record-gcol-segv.h5: one object size's upper bytes set to 0xff). Throws roughvib::Error
// naming the file, the byte offset, the field and its value. Reads the file a megabyte at a
// time (pread), so it never holds the file.
void CheckHdf5GlobalHeaps(const std::string& path);
// The same on bytes already in memory (MAT v7.3 files; `name` is used in messages).
void CheckHdf5GlobalHeaps(const unsigned char* data, std::size_t size, const std::string& name);

}  // namespace roughvib::io::internal
