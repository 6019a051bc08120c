#pragma once
// Byte-level structure checks of HDF5 files made before libhdf5 reads them (issue 17): the
// library trusts sizes and indices in a file and can die on a damaged one. No libhdf5 here.

#include <cstddef>
#include <string>

namespace roughvib::io::internal {

// Structural pre-check of the HDF5 file at `path` before the library reads it: every global
// heap collection (the "GCOL" blocks that hold variable-length strings, HDF5 file format spec
// III.E) lies inside the file and each object in it inside its collection. libhdf5 1.10 trusts
// these sizes and dies with SIGSEGV on a damaged one (issue 17's repro
// hdf5-record-gcol-segv.h5: one object size's upper bytes set to 0xff); and every reference
// to a heap object names an object its collection holds (H5HG_read indexes its table
// unchecked). Throws roughvib::Error naming the file, the byte offset, the field and its
// value. Reads the file a megabyte at a time (pread), twice, so it never holds the file; a
// file found sound is not read again while unchanged (same device, inode, size and mtime).
void CheckHdf5GlobalHeaps(const std::string& path);
// The same on bytes already in memory (MAT v7.3 files; `name` is used in messages).
void CheckHdf5GlobalHeaps(const unsigned char* data, std::size_t size, const std::string& name);

}  // namespace roughvib::io::internal
