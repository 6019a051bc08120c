// Reader and writer of LCPs in Siconos's text layout (numerics' linearComplementarity_newFromFile
// / _printInFile; line breaks carry no meaning, tokens are whitespace-separated):
//   n  storage(0 dense | 1 sparse block)  size0  size1  <matrix>  q[0..n-1]  [comment]
// Dense <matrix>: size0 size1 again, then size0*size1 numbers in COLUMN-MAJOR order (Siconos
// writes one column per line, so the text looks like M transposed). Sparse block (SBM):
//   nbblocks  blocknumber0 blocknumber1  cumulative row ends[blocknumber0]
//   cumulative column ends[blocknumber1]  filled1(=blocknumber0+1) filled2(=nbblocks)
//   block-row pointers[filled1]  block columns[filled2]  then per block b: b, its entries
//   column-major. Text after q is a comment.
#pragma once
#include <string>
#include <string_view>

#include <Eigen/Dense>

namespace roughvib::sim {

struct SiconosLcp {
  enum class Storage { kDense, kSparseBlock };
  Eigen::MatrixXd M;  // n x n, densified
  Eigen::VectorXd q;  // n
  Storage storage = Storage::kDense;
  std::string comment;  // trailing text after q, trimmed ("" if none)
};

// "dense" | "sparse-block".
std::string_view StorageName(SiconosLcp::Storage storage);

// Parses `text`; `source` names it in messages. Throws roughvib::Error naming source, line, the
// offending token and what was expected (e.g. "a.dat:7: expected a finite number for M(1,0)
// (column-major entry 2 of 4), found '1.x'"), for a truncated file, wrong or inconsistent
// dimensions (n < 1, n > 10000, rows or columns != n, bad block structure) or non-finite values.
SiconosLcp ParseSiconosLcp(std::string_view text, const std::string& source);

// Reads and parses a file; throws roughvib::Error naming the path if it cannot be read.
SiconosLcp ReadSiconosLcp(const std::string& path);

// Dense layout, 17 significant digits (round-trips exactly), readable by Siconos and by
// ParseSiconosLcp; `comment` (one line, optional) is appended after q. Throws roughvib::Error
// if M is not square or does not match q.
std::string FormatSiconosLcp(const Eigen::MatrixXd& M, const Eigen::VectorXd& q,
                             const std::string& comment = "");

}  // namespace roughvib::sim
