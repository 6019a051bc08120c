// Structural check of MAT v4 and v5 files before libmatio reads them. libmatio 1.5 reads
// corrupt deflate streams and bad checksums into garbage without an error, skips malformed
// elements silently and aborts on some truncated files; this walk finds those defects first
// and names file, byte offset, variable and field.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace roughvib::io::mat {

enum class MatKind { kV4, kV5, kV73 };

// Throws roughvib::Error naming `name`, the byte offset, the element and what is wrong.
// v7.3 (HDF5) files are left to the HDF5 library.
// `names` (optional) receives the v5 top-level variable names in file order.
MatKind CheckMatStructure(std::span<const std::uint8_t> file, const std::string& name,
                          std::vector<std::string>* names = nullptr);

}  // namespace roughvib::io::mat
