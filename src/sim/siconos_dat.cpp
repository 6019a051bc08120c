#include "sim/siconos_dat.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include "common/errors.h"
#include "common/format.h"

namespace roughvib::sim {

namespace {

constexpr long kMaxSize = 10000;  // n x n doubles: 800 MB; larger is surely a corrupt header

struct Token {
  std::string text;
  int line;
};

class Tokens {
 public:
  Tokens(std::string_view text, std::string source) : text_(text), source_(std::move(source)) {}

  [[noreturn]] void Fail(const Token& t, const std::string& what) const {
    throw Error(source_ + ":" + std::to_string(t.line) + ": expected " + what + ", found '" +
                t.text + "'");
  }
  [[noreturn]] void FailAt(int line, const std::string& message) const {
    throw Error(source_ + ":" + std::to_string(line) + ": " + message);
  }

  Token Next(const std::string& what) {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= text_.size())
      throw Error(source_ + ": unexpected end of file after line " + std::to_string(last_line_) +
                  ": expected " + what);
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    last_line_ = line_;
    return {std::string(text_.substr(start, pos_ - start)), line_};
  }

  long Int(const std::string& what, long lo, long hi) {
    const Token t = Next(what);
    errno = 0;
    char* end = nullptr;
    const long v = std::strtol(t.text.c_str(), &end, 10);
    if (end == t.text.c_str() || *end != '\0' || errno == ERANGE) Fail(t, "an integer for " + what);
    if (v < lo || v > hi)
      FailAt(t.line, what + " = " + t.text + " is outside the allowed range " + std::to_string(lo) +
                         " .. " + std::to_string(hi));
    return v;
  }

  double Real(const std::string& what) {
    const Token t = Next(what);
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(t.text.c_str(), &end);
    if (end == t.text.c_str() || *end != '\0' || !std::isfinite(v))
      Fail(t, "a finite number for " + what);
    return v;
  }

  std::string Rest() const {
    std::string s(text_.substr(pos_));
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) return {};
    const auto e = s.find_last_not_of(" \t\r\n");
    return s.substr(b, e - b + 1);
  }
  int line() const { return last_line_; }

 private:
  std::string_view text_;
  std::string source_;
  std::size_t pos_ = 0;
  int line_ = 1, last_line_ = 1;
};

std::string Entry(const char* name, long i, long j) {
  return std::string(name) + "(" + std::to_string(i) + "," + std::to_string(j) + ")";
}

void ReadDense(Tokens& t, Eigen::MatrixXd& M, long n) {
  const long r = t.Int("the repeated row count (size0)", 0, kMaxSize);
  const long c = t.Int("the repeated column count (size1)", 0, kMaxSize);
  if (r != n || c != n)
    t.FailAt(t.line(), "dense matrix header says " + std::to_string(r) + " x " + std::to_string(c) +
                           ", expected " + std::to_string(n) + " x " + std::to_string(n));
  const std::string of = " of " + std::to_string(n * n) + ", column-major)";
  for (long j = 0; j < n; ++j)
    for (long i = 0; i < n; ++i)
      M(i, j) = t.Real(Entry("M", i, j) + " (entry " + std::to_string(j * n + i + 1) + of);
}

// SparseBlockStructuredMatrix (SBM_write_in_file), densified.
void ReadSparseBlock(Tokens& t, Eigen::MatrixXd& M, long n) {
  const long nb = t.Int("the number of stored blocks (nbblocks)", 0, n * n);
  const long br = t.Int("the number of block rows (blocknumber0)", 1, n);
  const long bc = t.Int("the number of block columns (blocknumber1)", 1, n);
  auto ends = [&](long count, const char* name) {
    std::vector<long> e(count);
    for (long k = 0; k < count; ++k) {
      const std::string what = std::string(name) + "[" + std::to_string(k) + "]";
      e[k] = t.Int(what + " (cumulative block end)", k == 0 ? 1 : e[k - 1] + 1, n);
    }
    if (e.back() != n)
      t.FailAt(t.line(), std::string(name) + " ends at " + std::to_string(e.back()) +
                             ", expected the matrix size " + std::to_string(n));
    return e;
  };
  const std::vector<long> row_end = ends(br, "blocksize0");
  const std::vector<long> col_end = ends(bc, "blocksize1");
  t.Int("filled1 (= blocknumber0 + 1)", br + 1, br + 1);
  t.Int("filled2 (= nbblocks)", nb, nb);
  std::vector<long> row_ptr(br + 1);
  for (long k = 0; k <= br; ++k)
    row_ptr[k] = t.Int("index1_data[" + std::to_string(k) + "] (block-row pointer)",
                       k == 0 ? 0 : row_ptr[k - 1], k == 0 ? 0 : nb);
  if (row_ptr[br] != nb)
    t.FailAt(t.line(), "index1_data ends at " + std::to_string(row_ptr[br]) +
                           ", expected nbblocks = " + std::to_string(nb));
  std::vector<long> block_col(nb);
  for (long b = 0; b < nb; ++b)
    block_col[b] = t.Int("index2_data[" + std::to_string(b) + "] (block column)", 0, bc - 1);
  M.setZero();
  for (long brow = 0; brow < br; ++brow) {
    const long r0 = brow == 0 ? 0 : row_end[brow - 1], r1 = row_end[brow];
    for (long b = row_ptr[brow]; b < row_ptr[brow + 1]; ++b) {
      t.Int("the block number " + std::to_string(b), b, b);
      const long cb = block_col[b];
      const long c0 = cb == 0 ? 0 : col_end[cb - 1], c1 = col_end[cb];
      for (long j = c0; j < c1; ++j)
        for (long i = r0; i < r1; ++i)
          M(i, j) = t.Real(Entry("M", i, j) + " (block " + std::to_string(b) + ", column-major)");
    }
  }
}

}  // namespace

std::string_view StorageName(SiconosLcp::Storage storage) {
  return storage == SiconosLcp::Storage::kDense ? "dense" : "sparse-block";
}

SiconosLcp ParseSiconosLcp(std::string_view text, const std::string& source) {
  Tokens t(text, source);
  SiconosLcp p;
  const long n = t.Int("the problem size n", 1, kMaxSize);
  const long storage = t.Int("the storage type (0 dense, 1 sparse block)", 0, 1);
  const long rows = t.Int("the number of rows of M (size0)", 0, kMaxSize);
  const long cols = t.Int("the number of columns of M (size1)", 0, kMaxSize);
  if (rows != n || cols != n)
    t.FailAt(t.line(), "M is " + std::to_string(rows) + " x " + std::to_string(cols) +
                           ", expected n x n = " + std::to_string(n) + " x " + std::to_string(n));
  p.M.resize(n, n);
  if (storage == 0) {
    p.storage = SiconosLcp::Storage::kDense;
    ReadDense(t, p.M, n);
  } else {
    p.storage = SiconosLcp::Storage::kSparseBlock;
    ReadSparseBlock(t, p.M, n);
  }
  p.q.resize(n);
  for (long i = 0; i < n; ++i)
    p.q(i) = t.Real("q(" + std::to_string(i) + ") (entry " + std::to_string(i + 1) + " of " +
                    std::to_string(n) + ")");
  p.comment = t.Rest();
  return p;
}

SiconosLcp ReadSiconosLcp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the LCP file (" + std::strerror(errno) + ")");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw Error(path + ": read error");
  return ParseSiconosLcp(s.str(), path);
}

std::string FormatSiconosLcp(const Eigen::MatrixXd& M, const Eigen::VectorXd& q,
                             const std::string& comment) {
  const Eigen::Index n = q.size();
  if (M.rows() != n || M.cols() != n)
    throw Error("FormatSiconosLcp: M is " + std::to_string(M.rows()) + " x " +
                std::to_string(M.cols()) + ", q has " + std::to_string(n) + " entries");
  std::ostringstream s;
  s << n << "\n0\n" << n << "\n" << n << "\n" << n << "\t" << n << "\n";
  for (Eigen::Index j = 0; j < n; ++j) {  // one column of M per line
    for (Eigen::Index i = 0; i < n; ++i) s << (i ? " " : "") << FormatExact(M(i, j));
    s << "\n";
  }
  for (Eigen::Index i = 0; i < n; ++i) s << (i ? " " : "") << FormatExact(q(i));
  s << "\n";
  if (!comment.empty()) s << "\n" << comment << "\n";
  return s.str();
}

}  // namespace roughvib::sim
