// MATLAB .mat importer (v4, v5 incl. compressed, v7.3/HDF5) through libmatio.
//
// Variables become record content as follows (structs flattened as "s.field", struct arrays as
// "s(k).field", cells as "c{k}", k 1-based):
//  - numeric / logical arrays with >= 2 elements -> channels. A vector is one channel; an
//    N x M x ... array has its samples along the first dimension and one channel per column,
//    named "a(:,j)" / "a(:,j,k)". Complex arrays give "name.re" and "name.im" channels.
//    Sparse matrices are expanded to dense.
//  - scalars and strings -> attributes["variables"][name] (top-level record keys like load_N also
//    fill the record, see binary::ApplyRecordMetadata; speeds give spindle_rpm, ApplySpeed).
//  - objects, function handles, opaque (MCOS) classes -> skipped with a warning.
// Time base per array from the nearest scope (its struct, enclosing structs, the top level):
// the sample rate given (--rate-Hz); a scalar sample-rate variable (fs, Fs, sr, sample_rate, ...,
// *_Sample_Rate) or sample-interval variable (dt, Ts, ...); a strictly increasing time vector
// (t, time, time_s, Time_*) which must be a uniform grid within ImportOptions::max_time_jitter
// (io/internal/timebase.h) unless ImportOptions::resample. With a time vector only the vectors of
// its length are channels (others are listed in a warning); an array without any time base fails
// the read, which asks for the sample rate. The rules in user terms: data_schema/record.md, "MATLAB
// .mat".
#include <matio.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>

#include "common/format.h"
#include "common/json_optional.h"
#include "io/formats/binary_common.h"
#include "io/formats/mat.h"
#include "io/formats/mat_check.h"
#include "io/formats/readers.h"
#include "io/internal/channel_unit.h"
#include "io/internal/hdf5_util.h"
#include "io/internal/text.h"
#include "io/internal/time_names.h"
#include "io/internal/timebase.h"
#include "io/metadata.h"
#include "io/units.h"

namespace roughvib::io {
namespace {

// --rate-Hz replaces every rate the file states (a time vector still gives t0).
constexpr RateUse kMatRateUse = RateUse::kOverrides;

// matio reports through a global log function; the default one aborts on errors. Ours records
// the messages so the importer can throw them.
thread_local std::vector<std::string>* g_mat_log = nullptr;

void MatLog(int level, char* message) {
  if (g_mat_log && (level & (MATIO_LOG_LEVEL_ERROR | MATIO_LOG_LEVEL_CRITICAL)))
    g_mat_log->push_back(message ? binary::SanitizeUtf8(message) : "unknown matio error");
}

void InstallLogger() {
  static std::once_flag once;
  std::call_once(once, [] { Mat_LogInitFunc("roughvib", &MatLog); });
}

struct Var {
  std::string name;
  std::vector<std::size_t> dims;
  std::vector<double> re, im;  // column-major
  bool complex = false;
  bool logical = false;
  std::string cls;
};

struct Content {
  std::vector<Var> arrays;
  nlohmann::json scalars = nlohmann::json::object();
  std::vector<std::string> warnings;
};

std::size_t Numel(const matvar_t* v) {
  std::size_t n = 1;
  for (int i = 0; i < v->rank; ++i) n *= v->dims[i];
  return n;
}

template <typename T>
void Append(const void* p, std::size_t n, std::vector<double>& out) {
  const T* t = static_cast<const T*>(p);
  for (std::size_t i = 0; i < n; ++i) out.push_back(static_cast<double>(t[i]));
}

// Each numeric MATLAB class, the matio storage type of the same values, and their conversion.
struct NumericKind {
  matio_classes cls;
  matio_types type;
  void (*append)(const void*, std::size_t, std::vector<double>&);
};
constexpr NumericKind kNumericKinds[] = {
    {MAT_C_DOUBLE, MAT_T_DOUBLE, Append<double>},
    {MAT_C_SINGLE, MAT_T_SINGLE, Append<float>},
    {MAT_C_INT8, MAT_T_INT8, Append<std::int8_t>},
    {MAT_C_UINT8, MAT_T_UINT8, Append<std::uint8_t>},
    {MAT_C_INT16, MAT_T_INT16, Append<std::int16_t>},
    {MAT_C_UINT16, MAT_T_UINT16, Append<std::uint16_t>},
    {MAT_C_INT32, MAT_T_INT32, Append<std::int32_t>},
    {MAT_C_UINT32, MAT_T_UINT32, Append<std::uint32_t>},
    {MAT_C_INT64, MAT_T_INT64, Append<std::int64_t>},
    {MAT_C_UINT64, MAT_T_UINT64, Append<std::uint64_t>},
};

// Appends `n` values of matio storage type `t` at `p` as doubles; false for a type that is not
// numeric. Sparse storage holds values in the storage type (data_type).
bool TypedToDoubles(const void* p, matio_types t, std::size_t n, std::vector<double>& out) {
  const auto* k = std::find_if(std::begin(kNumericKinds), std::end(kNumericKinds),
                               [&](const NumericKind& x) { return x.type == t; });
  if (k == std::end(kNumericKinds)) return false;
  k->append(p, n, out);
  return true;
}

// The same for `n` values of numeric class `cls` (matio converts data to its class).
bool ToDoubles(const void* p, matio_classes cls, std::size_t n, std::vector<double>& out) {
  if (!p) return n == 0;
  for (const NumericKind& k : kNumericKinds)
    if (k.cls == cls) return TypedToDoubles(p, k.type, n, out);
  return false;
}

void AppendUtf8(std::string& s, std::uint32_t cp) {
  if (cp < 0x80) {
    s += static_cast<char>(cp);
  } else if (cp < 0x800) {
    s += static_cast<char>(0xC0 | (cp >> 6));
    s += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    s += static_cast<char>(0xE0 | (cp >> 12));
    s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    s += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    s += static_cast<char>(0xF0 | (cp >> 18));
    s += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    s += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// Whether v's data holds the n elements its dimensions say. libmatio hands over a damaged
// element's data as stored, whatever the dimensions (issue 17's sanitizer run: a char array
// inflated from a damaged zlib stream held fewer bytes than its dimensions, read past its end).
bool HoldsElements(const matvar_t* v, std::size_t n) {
  const std::size_t size = v->data_size > 0 ? static_cast<std::size_t>(v->data_size) : 1;
  return v->data && n <= v->nbytes / size;
}

std::string ShortDataWarning(const matvar_t* v, const std::string& name, std::size_t n) {
  return "variable " + name + ": its data holds " + std::to_string(v->nbytes) +
         " bytes, its dimensions need " + std::to_string(n) + " elements of " +
         std::to_string(v->data_size) + " bytes; skipped (damaged file)";
}

// A char array as UTF-8: one string for a row vector, else a JSON array of its rows.
// Precondition: HoldsElements(v, Numel(v)).
nlohmann::json CharValue(const matvar_t* v) {
  const std::size_t rows = v->rank >= 1 ? v->dims[0] : 0;
  const std::size_t n = Numel(v);
  const std::size_t cols = rows ? n / rows : 0;
  if (n == 0 || !v->data) return "";
  if (v->data_type == MAT_T_UTF8 && rows == 1) {
    // miUTF8 row: bytes as stored (may be multi-byte); invalid bytes -> U+FFFD.
    return binary::SanitizeUtf8(std::string_view(static_cast<const char*>(v->data), v->nbytes));
  }
  std::vector<std::uint32_t> units(n);
  for (std::size_t i = 0; i < n; ++i) {
    switch (v->data_size) {
      case 1:
        units[i] = static_cast<const std::uint8_t*>(v->data)[i];
        break;
      case 2:
        units[i] = static_cast<const std::uint16_t*>(v->data)[i];
        break;
      case 4:
        units[i] = static_cast<const std::uint32_t*>(v->data)[i];
        break;
      default:
        units[i] = static_cast<const std::uint8_t*>(v->data)[i];
    }
  }
  const bool utf16 = v->data_size == 2;
  auto row = [&](std::size_t r) {
    std::string s;
    for (std::size_t c = 0; c < cols; ++c) {
      std::uint32_t u = units[r + c * rows];
      if (utf16 && u >= 0xD800 && u < 0xDC00 && c + 1 < cols) {
        std::uint32_t lo = units[r + (c + 1) * rows];
        if (lo >= 0xDC00 && lo < 0xE000) {
          AppendUtf8(s, 0x10000 + ((u - 0xD800) << 10) + (lo - 0xDC00));
          ++c;
          continue;
        }
      }
      if (u == 0) continue;
      AppendUtf8(s, u);
    }
    return binary::SanitizeUtf8(s);
  };
  if (rows == 1) return row(0);
  nlohmann::json a = nlohmann::json::array();
  for (std::size_t r = 0; r < rows; ++r) a.push_back(row(r));
  return a;
}

void Collect(matvar_t* v, const std::string& name, Content& out, int depth);

void CollectNumeric(matvar_t* v, const std::string& name, Content& out) {
  Var var;
  var.name = name;
  var.dims.assign(v->dims, v->dims + v->rank);
  var.logical = v->isLogical;
  const std::size_t n = Numel(v);
  var.complex = v->isComplex;
  if (v->class_type == MAT_C_SPARSE) {
    auto* sp = static_cast<mat_sparse_t*>(v->data);
    const std::size_t rows = v->dims[0], cols = v->rank > 1 ? v->dims[1] : 1;
    var.re.assign(rows * cols, 0.0);
    if (v->isComplex) var.im.assign(rows * cols, 0.0);
    if (sp && sp->ndata > 0) {
      std::vector<double> re, im;
      const void* rp = v->isComplex ? static_cast<mat_complex_split_t*>(sp->data)->Re : sp->data;
      if (!TypedToDoubles(rp, v->data_type, sp->ndata, re)) {
        out.warnings.push_back("variable " + name + ": sparse storage type not supported; skipped");
        return;
      }
      if (v->isComplex)
        TypedToDoubles(static_cast<mat_complex_split_t*>(sp->data)->Im, v->data_type, sp->ndata,
                       im);
      for (std::size_t c = 0; c + 1 < sp->njc && c < cols; ++c)
        for (std::uint32_t k = sp->jc[c]; k < sp->jc[c + 1] && k < sp->nir && k < sp->ndata; ++k) {
          if (sp->ir[k] >= rows) continue;
          var.re[sp->ir[k] + c * rows] = re[k];
          if (v->isComplex) var.im[sp->ir[k] + c * rows] = im[k];
        }
    }
  } else if (n > 0 && v->data && !HoldsElements(v, n)) {
    out.warnings.push_back(ShortDataWarning(v, name, n));
    return;
  } else if (v->isComplex) {
    auto* cs = static_cast<mat_complex_split_t*>(v->data);
    if (!cs || !ToDoubles(cs->Re, v->class_type, n, var.re) ||
        !ToDoubles(cs->Im, v->class_type, n, var.im)) {
      out.warnings.push_back("variable " + name + ": complex data could not be read; skipped");
      return;
    }
  } else if (!ToDoubles(v->data, v->class_type, n, var.re)) {
    out.warnings.push_back("variable " + name + ": data could not be read; skipped");
    return;
  }
  const std::size_t numel = var.re.size();
  if (numel == 0) {
    out.scalars[name] = nlohmann::json::array();  // [] in MATLAB
    return;
  }
  if (numel == 1) {
    if (var.logical)
      out.scalars[name] = var.re[0] != 0;
    else if (var.complex)
      out.scalars[name] = nlohmann::json::array({JsonOrNull(var.re[0]), JsonOrNull(var.im[0])});
    else
      out.scalars[name] = JsonOrNull(var.re[0]);
    return;
  }
  out.arrays.push_back(std::move(var));
}

void Collect(matvar_t* v, const std::string& name, Content& out, int depth) {
  if (!v) return;
  if (depth > 32) {
    out.warnings.push_back("variable " + name + ": nesting deeper than 32 levels; skipped");
    return;
  }
  const std::size_t n = Numel(v);
  switch (v->class_type) {
    case MAT_C_DOUBLE:
    case MAT_C_SINGLE:
    case MAT_C_INT8:
    case MAT_C_UINT8:
    case MAT_C_INT16:
    case MAT_C_UINT16:
    case MAT_C_INT32:
    case MAT_C_UINT32:
    case MAT_C_INT64:
    case MAT_C_UINT64:
    case MAT_C_SPARSE:
      CollectNumeric(v, name, out);
      return;
    case MAT_C_CHAR:
      if (n > 0 && v->data && !HoldsElements(v, n)) {
        out.warnings.push_back(ShortDataWarning(v, name, n));
        return;
      }
      out.scalars[name] = CharValue(v);
      return;
    case MAT_C_STRUCT: {
      const unsigned nf = Mat_VarGetNumberOfFields(v);
      char* const* fields = Mat_VarGetStructFieldnames(v);
      if (nf == 0 || n == 0) {
        out.scalars[name] = nlohmann::json::object();
        return;
      }
      for (std::size_t k = 0; k < n; ++k)
        for (unsigned f = 0; f < nf; ++f) {
          std::string fname = fields && fields[f] ? fields[f] : std::to_string(f);
          std::string sub =
              n == 1 ? name + "." + fname : name + "(" + std::to_string(k + 1) + ")." + fname;
          Collect(Mat_VarGetStructFieldByIndex(v, f, k), sub, out, depth + 1);
        }
      return;
    }
    case MAT_C_CELL:
      for (std::size_t k = 0; k < n; ++k) {
        matvar_t* c = Mat_VarGetCell(v, static_cast<int>(k));
        std::string sub = name + "{" + std::to_string(k + 1) + "}";
        if (c) Collect(c, sub, out, depth + 1);
      }
      return;
    case MAT_C_OBJECT:
    case MAT_C_FUNCTION:
    case MAT_C_OPAQUE:
    default:
      out.warnings.push_back("variable " + name + " is a MATLAB " +
                             (v->class_type == MAT_C_OBJECT     ? std::string("object")
                              : v->class_type == MAT_C_FUNCTION ? std::string("function handle")
                              : v->class_type == MAT_C_OPAQUE
                                  ? std::string("opaque (MCOS) object")
                                  : "class " + std::to_string(v->class_type)) +
                             ": not imported");
  }
}

std::string Leaf(const std::string& name) {
  auto p = name.find_last_of(".}");
  return p == std::string::npos ? name : name.substr(p + 1);
}

// The struct (or cell) a flattened name lies in: "s(2).fs" -> "s(2)", "a.b.c" -> "a.b",
// "c{3}" -> "c"; a top-level name -> "" (the file's top level).
std::string Parent(const std::string& name) {
  auto p = name.find_last_of(".{");
  return p == std::string::npos ? std::string() : name.substr(0, p);
}

// Sample-rate and sample-interval names: the one list of io/internal/time_names.h.
bool IsRateName(const std::string& leaf) { return internal::IsSampleRateName(leaf); }
bool IsIntervalName(const std::string& leaf) { return internal::IsSampleIntervalName(leaf); }

bool IsTimeName(const std::string& leaf) {
  std::string l = binary::Lower(leaf);
  for (const char* k : {"t", "time", "times", "time_s", "t_s", "timestamp", "timestamps"})
    if (l == k) return true;
  return l.starts_with("time_") || l.ends_with("_time");
}

// Speed scalars [rpm]: "rpm" or any name ending in it (CWRU "X105RPM", "spindle_rpm").
bool IsRpmName(const std::string& leaf) { return binary::Lower(leaf).ends_with("rpm"); }

// Shaft-rate scalars [Hz]. `beside_sample_rate`: the struct also holds a sample-rate variable,
// so a plain "rate" cannot be the sample rate (MFPT's bearing.rate beside bearing.sr).
bool IsShaftRateName(const std::string& leaf, bool beside_sample_rate) {
  std::string l = binary::Lower(leaf);
  for (const char* k : {"shaft_rate", "shaft_rate_hz", "shaft_hz", "shaft_speed_hz", "shaftratehz"})
    if (l == k) return true;
  return beside_sample_rate && l == "rate";
}

bool IsVector(const Var& v) {
  std::size_t big = 0;
  for (auto d : v.dims) big += d > 1;
  return big <= 1;
}

// Opens `path` (after the structure check), reads every variable into `content`; file-level
// facts go to `rec.attributes`. `names` receives the top-level names in file order.
void LoadContent(const std::string& path, Content& content, Record& rec,
                 std::vector<std::string>& names) {
  InstallLogger();
  std::vector<std::string> log;
  g_mat_log = &log;
  struct Reset {
    ~Reset() { g_mat_log = nullptr; }
  } reset;
  auto fail_log = [&](const std::string& what) {
    std::string m = path + ": " + what;
    // matio forwards HDF5's whole error stack ("HDF5 error #000 in H5Fopen() file : ../src/H5F.c:
    // 413 major: ..."): our words only, the library's with ROUGHVIB_VERBOSE=1 (first two entries).
    const char* verbose = std::getenv("ROUGHVIB_VERBOSE");
    const bool show = verbose && *verbose && std::string(verbose) != "0";
    if (!show && !log.empty())
      m += " (the file is damaged or not a MATLAB file; ROUGHVIB_VERBOSE=1 shows libmatio's "
           "messages)";
    for (std::size_t i = 0; show && i < log.size() && i < 2; ++i) {
      std::string l = log[i];
      for (char& c : l)
        if (c == '\n' || c == '\t') c = ' ';
      m += "; matio: " + l;
    }
    throw Error(m);
  };
  std::vector<std::string> top_names;
  {
    const std::vector<std::uint8_t> bytes = binary::ReadWholeFile(path);
    if (bytes.empty()) throw Error(path + ": empty file");
    if (mat::CheckMatStructure(bytes, path, &top_names) == mat::MatKind::kV73)
      internal::CheckHdf5BeforeReading(bytes.data(), bytes.size(),
                                       path);  // v7.3 is HDF5: before libhdf5 trusts them
  }
  std::unique_ptr<mat_t, int (*)(mat_t*)> mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY), &Mat_Close);
  if (!mat) fail_log("not a MATLAB .mat file libmatio can open (v4, v5, v7.3)");
  const mat_ft ver = Mat_GetVersion(mat.get());
  rec.attributes["mat_version"] = ver == MAT_FT_MAT73  ? "7.3"
                                  : ver == MAT_FT_MAT5 ? "5"
                                  : ver == MAT_FT_MAT4 ? "4"
                                                       : "unknown";
  if (const char* h = Mat_GetHeader(mat.get()); h && *h)
    rec.attributes["mat_header"] = binary::SanitizeUtf8(h);

  for (;;) {
    matvar_t* v = Mat_VarReadNext(mat.get());
    if (!log.empty()) {
      if (v) Mat_VarFree(v);
      fail_log("corrupt or unreadable variable" +
               (names.empty() ? std::string() : " after '" + names.back() + "'"));
    }
    if (!v) break;
    std::unique_ptr<matvar_t, void (*)(matvar_t*)> guard(v, &Mat_VarFree);
    // matio drops names stored as miUTF8; the structure check read them.
    const std::size_t index = names.size();
    std::string name = v->name && *v->name        ? binary::SanitizeUtf8(v->name)
                       : index < top_names.size() ? top_names[index]
                                                  : "";
    names.push_back(name);
    if (name.empty()) continue;  // unnamed subsystem data (MCOS class definitions)
    Collect(v, name, content, 0);
    if (!log.empty()) fail_log("corrupt data in variable '" + name + "'");
  }
  if (names.empty()) throw Error(path + ": no variables in this .mat file");
}

// A sample rate and where it came from ("variable bearing.sr [Hz]").
struct Rate {
  std::optional<double> Hz;
  std::string from;
};

// What one struct (or the top level, scope "") holds for the time base: its sample-rate or
// sample-interval scalar and its time vector.
struct Scope {
  Rate rate;
  const Var* time = nullptr;
};

// The scopes of `content` that hold a time base. Per scope a sample-rate name (IsRateName) wins
// over a sample-interval name (IsIntervalName), then the first name in sorted order; another one
// giving a different rate is a warning. The time vector is the first real vector named like one
// (IsTimeName) whose values strictly increase.
std::map<std::string, Scope> TimeScopes(const std::string& path, const Content& content,
                                        Record& rec) {
  std::map<std::string, Scope> scopes;
  for (bool interval : {false, true})
    for (const auto& [k, val] : content.scalars.items()) {
      if (!val.is_number() || !(val.get<double>() > 0) || !std::isfinite(val.get<double>()))
        continue;
      if (!(interval ? IsIntervalName(Leaf(k)) : IsRateName(Leaf(k)))) continue;
      const double Hz = interval ? 1.0 / val.get<double>() : val.get<double>();
      Rate& r = scopes[Parent(k)].rate;
      if (!r.Hz) {
        r.Hz = Hz;
        r.from = "variable " + k + (interval ? " [s]" : " [Hz]");
      } else if (std::abs(Hz - *r.Hz) > 1e-9 * *r.Hz) {  // beyond rounding of a printed rate
        rec.warnings.push_back(path + ": variable " + k + " gives a sample rate of " +
                               FormatNumber(Hz, 9) + " Hz but " + r.from + " gives " +
                               FormatNumber(*r.Hz, 9) + " Hz; using the latter");
      }
    }
  for (const Var& v : content.arrays) {
    if (v.complex || !IsVector(v) || v.re.size() < 2 || !IsTimeName(Leaf(v.name))) continue;
    bool inc = true;
    for (std::size_t k = 1; k < v.re.size() && inc; ++k) inc = v.re[k] > v.re[k - 1];
    Scope& s = scopes[Parent(v.name)];
    if (inc && !s.time) s.time = &v;
  }
  return scopes;
}

// Where the channels' samples lie in time: t0 + k dt, or resampled onto it from `time`.
struct MatTime {
  const Var* time = nullptr;  // the time vector, if any
  double t0 = 0, dt = 0;
  bool resampled = false;
  std::string from;  // attributes["time_base_from"]
};

// The time base from a time vector and/or a rate (at least one given): a rate wins over the
// vector's spacing (a warning when they differ by more than 0.1 %); without a rate the vector
// must be a uniform grid within options.max_time_jitter (CheckTimeBase), or is resampled when
// options.resample. Throws for a non-uniform vector without resampling.
MatTime TimeBaseOf(const std::string& path, const ImportOptions& options, const Rate& rate,
                   const Var* time, Record& rec) {
  MatTime tb;
  tb.time = time;
  tb.from = rate.from;
  if (!time) {
    tb.dt = 1.0 / *rate.Hz;
    return tb;
  }
  const auto& t = time->re;
  tb.t0 = t.front();
  const double mean = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  if (rate.Hz) {
    tb.dt = 1.0 / *rate.Hz;
    if (std::abs(mean - tb.dt) > 1e-3 * tb.dt)
      rec.warnings.push_back(path + ": time vector " + time->name + " has mean spacing " +
                             std::to_string(mean) + " s but " + rate.from + " gives " +
                             std::to_string(tb.dt) + " s; using the latter");
    return tb;
  }
  const internal::TimeBase grid = internal::CheckTimeBase(t, options.max_time_jitter);
  if (grid.bad != 0 && (grid.non_increasing || !options.resample))
    throw Error(path + ": time vector " + time->name + ", sample " + std::to_string(grid.bad) +
                ": " + grid.why +
                (grid.non_increasing ? ""
                                     : "; pass --resample (campaign key \"resample\") or give the "
                                       "sample rate (--rate-Hz)"));
  tb.t0 = grid.t0;
  tb.dt = grid.dt;
  tb.resampled = grid.bad != 0;
  tb.from = "time vector " + time->name;
  return tb;
}

// The channels of array `v` on the time base `tb`: a vector is one channel, an N x M x ...
// array one per column ("a(:,j,k)"), complex arrays ".re" and ".im". False (nothing added) when
// `tb` has a time vector of another length.
bool AddChannels(const Var& v, const MatTime& tb, Record& rec) {
  auto add = [&](const std::string& name, std::vector<double> samples) {
    Channel ch;
    ch.name = name;
    // Linear interpolation onto the uniform grid t0 + k*dt covering the time vector.
    ch.samples = tb.resampled ? internal::ResampleLinear(tb.time->re, samples, tb.t0, tb.dt,
                                                         internal::GridEnd::kUniform)
                              : std::move(samples);
    ch.t0_s = tb.t0;
    ch.dt_s = tb.dt;
    ch.attributes["mat_variable"] = v.name;
    ch.attributes["mat_dims"] = v.dims;
    ch.attributes["time_base_from"] = tb.from;
    if (v.logical) ch.attributes["logical"] = true;
    rec.channels.push_back(std::move(ch));
  };
  const std::size_t rows = IsVector(v) ? v.re.size() : v.dims.at(0);
  if (tb.time && rows != tb.time->re.size()) return false;
  const std::size_t cols = v.re.size() / rows;
  for (int part = 0; part < (v.complex ? 2 : 1); ++part) {
    const auto& src = part == 0 ? v.re : v.im;
    const std::string suffix = v.complex ? (part == 0 ? ".re" : ".im") : "";
    if (cols == 1) {
      add(v.name + suffix, src);
      continue;
    }
    for (std::size_t c = 0; c < cols; ++c) {
      std::string idx;
      std::size_t rem = c;
      for (std::size_t d = 1; d < v.dims.size(); ++d) {
        idx.append(1, ',').append(std::to_string(rem % v.dims[d] + 1));
        rem /= v.dims[d];
      }
      add(v.name + "(:" + idx + ")" + suffix,
          std::vector<double>(src.begin() + static_cast<std::ptrdiff_t>(c * rows),
                              src.begin() + static_cast<std::ptrdiff_t>((c + 1) * rows)));
    }
  }
  return true;
}

// Comma-separated, at most 24 items (a struct array can hold thousands).
std::string List(const std::vector<std::string>& items) {
  std::string s;
  for (std::size_t k = 0; k < items.size() && k < 24; ++k) s += (s.empty() ? "" : ", ") + items[k];
  if (items.size() > 24) s += ", ... (" + std::to_string(items.size()) + " in all)";
  return s;
}

// Adds the channels of every array to `rec`, each on the time base of the nearest scope that has
// one: its own struct, then each enclosing struct, the top level last; the rate and the time
// vector are looked up separately that way. A given rate (--rate-Hz) replaces every rate found.
// Time vectors are not channels. Throws, naming the arrays, when some have no time base.
void AddAllChannels(const std::string& path, const ImportOptions& options, const Content& content,
                    Record& rec) {
  std::optional<Rate> given;
  if (const auto rate = GivenRate(options, kMatRateUse)) given = Rate{*rate, "--rate-Hz"};
  const std::map<std::string, Scope> scopes = TimeScopes(path, content, rec);
  std::map<std::pair<const Var*, std::string>, MatTime>
      bases;                                               // (time vector, rate source) -> base
  std::map<const Var*, std::vector<std::string>> skipped;  // time vector -> arrays of other length
  std::vector<std::string> missing;
  std::vector<std::string> rate_differs;
  nlohmann::json from = nlohmann::json::object(), vectors = nlohmann::json::object();
  for (const Var& v : content.arrays) {
    const Rate* rate = nullptr;
    const Var* time = nullptr;
    for (std::string s = Parent(v.name);; s = Parent(s)) {
      if (auto it = scopes.find(s); it != scopes.end()) {
        if (!rate && it->second.rate.Hz) rate = &it->second.rate;
        if (!time) time = it->second.time;
      }
      if (s.empty()) break;
    }
    bool is_time = false;
    for (const auto& [name, sc] : scopes) is_time |= sc.time == &v;
    if (is_time) continue;
    if (given && rate && std::abs(*rate->Hz - *given->Hz) > 1e-9 * *given->Hz)
      rate_differs.push_back(rate->from + " = " + FormatNumber(*rate->Hz, 9) + " Hz");
    if (given) rate = &*given;
    if (!rate && !time) {
      missing.push_back(v.name);
      continue;
    }
    const Rate none;
    const auto key = std::make_pair(time, rate ? rate->from : std::string());
    auto it = bases.find(key);
    if (it == bases.end())
      it = bases.emplace(key, TimeBaseOf(path, options, rate ? *rate : none, time, rec)).first;
    const MatTime& tb = it->second;
    if (!AddChannels(v, tb, rec)) {
      skipped[time].push_back(
          v.name + " (" + std::to_string(IsVector(v) ? v.re.size() : v.dims.at(0)) + " samples)");
      continue;
    }
    from[v.name] = tb.from;
    if (time) vectors[v.name] = time->name;
    if (tb.resampled && !rec.attributes.contains("resampled"))
      rec.attributes["resampled"] = {{"from", time->name}, {"method", "linear"}, {"dt_s", tb.dt}};
  }
  if (!missing.empty()) {
    std::vector<std::string> all;
    for (const Var& v : content.arrays) all.push_back(v.name);
    for (const auto& [k, val] : content.scalars.items()) all.push_back(k);
    throw Error(path + ": no time base for " + List(missing) +
                ": no time vector (t, time, time_s, Time_*), no sample-rate variable (fs, Fs, sr, "
                "sample_rate, "
                "*_Sample_Rate) and no sample-interval variable (dt, Ts) in its struct, an "
                "enclosing struct or at the "
                "top level, among the variables [" +
                List(all) + "]; give the sample rate (--rate-Hz, campaign key \"rate_Hz\")");
  }
  if (!rate_differs.empty())
    rec.warnings.push_back(path + ": the given sample rate " + FormatNumber(*given->Hz, 9) +
                           " Hz replaces what the file states: " + List(rate_differs));
  for (const auto& [time, names] : skipped)
    rec.warnings.push_back(path + ": variables whose length differs from the time vector " +
                           time->name + " (" + std::to_string(time->re.size()) +
                           ") not imported as channels: " + List(names));
  for (const auto& [key, tb] : bases)
    if (tb.resampled)
      rec.warnings.push_back(path + ": non-uniform time vector " + tb.time->name +
                             " resampled linearly to dt = " + std::to_string(tb.dt) + " s");
  // One time base for all channels (the usual case) is one string, else per variable.
  std::set<std::string> distinct;
  for (const auto& [k, f] : from.items()) distinct.insert(f.get<std::string>());
  std::set<std::string> distinct_vectors;
  for (const auto& [k, f] : vectors.items()) distinct_vectors.insert(f.get<std::string>());
  if (!from.empty())
    rec.attributes["time_base_from"] =
        distinct.size() == 1 ? nlohmann::json(*distinct.begin()) : from;
  if (!vectors.empty())
    rec.attributes["time_vector"] = distinct_vectors.size() == 1 && vectors.size() == from.size()
                                        ? nlohmann::json(*distinct_vectors.begin())
                                        : vectors;
}

// spindle_rpm from the file's scalars: a number named like a speed in rpm (IsRpmName), or a
// shaft rate in Hz (IsShaftRateName) times 60. Several that disagree set nothing and warn. The
// source goes to attributes["spindle_rpm_from"]; the scalars stay in attributes["variables"].
void ApplySpeed(const std::string& path, const Content& content, Record& rec) {
  std::set<std::string> rate_scopes;
  for (const auto& [k, val] : content.scalars.items())
    if (val.is_number() && IsRateName(Leaf(k))) rate_scopes.insert(Parent(k));
  struct Speed {
    std::string var;
    double rpm;
    std::string from;
  };
  std::vector<Speed> found;
  for (const auto& [k, val] : content.scalars.items()) {
    if (!val.is_number() || !std::isfinite(val.get<double>()) || val.get<double>() < 0) continue;
    const double x = val.get<double>();
    if (IsRpmName(Leaf(k)))
      found.push_back({k, x, "variable " + k + " [rpm]"});
    else if (IsShaftRateName(Leaf(k), rate_scopes.contains(Parent(k))))
      found.push_back(
          {k, 60 * x, "variable " + k + " = " + FormatShortest(x) + " Hz (shaft rate) x 60"});
  }
  if (found.empty()) return;
  std::vector<std::string> all;
  bool agree = true;
  for (const Speed& s : found) {
    all.push_back(s.var + " -> " + FormatShortest(s.rpm) + " rpm");
    agree &= std::abs(s.rpm - found.front().rpm) <= 1e-9 * found.front().rpm;  // rounding only
  }
  if (!agree) {
    rec.warnings.push_back(path + ": speed variables disagree (" + List(all) +
                           "); spindle_rpm not set (give it with --rpm)");
    return;
  }
  SetMetadata(rec, "spindle_rpm", FormatShortest(found.front().rpm),
              path + ": variable " + found.front().var);
  std::string src;
  for (const Speed& s : found) src += (src.empty() ? "" : "; ") + s.from;
  rec.attributes["spindle_rpm_from"] = src;
}

// A struct's unit field: `units`, `unit`, `Unit`, `Units` (any case) holding a string. It
// applies to the numeric arrays of its own struct (NI-style `accel.data` beside
// `accel.units = 'm/s^2'`), not to nested structs' nor to the top level's.
bool IsUnitName(const std::string& leaf) {
  const std::string l = binary::Lower(leaf);
  return l == "unit" || l == "units";
}

// Sets the unit of every channel whose array lies directly in a struct with a unit field and
// converts its samples to SI (value_SI = scale * value + offset, one rounding: SiScaler). An
// unknown unit leaves the channel's unit empty and its samples as stored, with a warning naming
// the file, the variable and the value (the binary formats' rule, data_schema/record.md).
void ApplyUnitFields(const std::string& path, const Content& content, Record& rec) {
  for (const auto& [k, val] : content.scalars.items()) {
    if (!val.is_string() || Parent(k).empty() || !IsUnitName(Leaf(k))) continue;
    const std::string unit = val.get<std::string>();
    bool any = false, known = true;
    for (Channel& ch : rec.channels) {
      const auto var = ch.attributes.find("mat_variable");
      if (var == ch.attributes.end() || Parent(var->get<std::string>()) != Parent(k)) continue;
      any = true;
      known = internal::SetChannelUnit(ch, unit, internal::UnknownUnit::kLeaveEmpty);
      if (!known) continue;
      const SiScaler to_si(ch.si_scale, ch.si_offset);
      if (!to_si.identity())
        for (double& x : ch.samples) x = to_si(x);
      ch.attributes["unit_from"] = "variable " + k;
    }
    if (any && !known && !internal::Trim(unit).empty())
      rec.warnings.push_back(path + ": variable " + k + " = \"" + unit +
                             "\": not a unit roughvib knows (see data_schema/record.md, Units); "
                             "the arrays of " +
                             Parent(k) +
                             " are kept as stored, unit left empty (give it with --units)");
  }
}

// The record key a MAT scalar `leaf` names: the key itself in any case (`load_N`, `LOAD_N`), a
// numeric key's field name (`mass_kg` for slider_mass_kg, `range_m`), or, with *loose set, one
// of the looser spellings of text headers (`load`, `speed`). Speeds in rpm are ApplySpeed's.
const MetadataKey* MatMetadataKey(const std::string& leaf, bool* loose) {
  const std::string l = binary::Lower(leaf);
  *loose = false;
  for (const MetadataKey& k : MetadataKeys()) {
    if (k.key == "spindle_rpm") continue;
    if (l == binary::Lower(k.key) || (k.number && l == binary::Lower(k.field))) return &k;
  }
  for (const MetadataKey& k : MetadataKeys()) {
    if (k.key == "spindle_rpm") continue;
    for (std::string_view a : k.aliases)
      if (l == a) {
        *loose = true;
        return &k;
      }
  }
  return nullptr;
}

// The record's metadata from the file's scalars, at any depth: `load_N = 0.45` at the top level,
// `info.load_N = 0.45`, `meta.load = '450 mN'`, `info.mass_kg`, `info.surface`. A number under the
// key's own name is in the key's unit; a string is a number with its unit (ReadMetadataNumber, as
// text headers are read). A looser spelling needs the unit in a string: without one (MFPT's
// `bearing.load = '25'`) it stays in attributes["variables"] only. A refused value is noted
// (NoteMetadataNotUsed); a bad value under the key's own name is an error, as in text headers.
// Several variables for one key: agreeing ones set it, disagreeing ones set nothing and warn.
// Where each value came from: attributes["<key>_from"].
void ApplyStructMetadata(const std::string& path, const Content& content, Record& rec) {
  struct Found {
    std::string var;
    nlohmann::json value;  // number in the key's unit, or text
  };
  std::map<const MetadataKey*, std::vector<Found>> found;
  for (const auto& [k, val] : content.scalars.items()) {
    bool loose = false;
    const MetadataKey* key = MatMetadataKey(Leaf(k), &loose);
    if (!key || !(val.is_number() || val.is_string())) continue;
    if (!key->number) {
      if (!loose && val.is_string()) found[key].push_back({k, val});
      continue;
    }
    const std::string where = path + ": variable " + k;
    if (val.is_number()) {
      if (loose) continue;  // a bare number under a looser spelling: its unit is unknown
      if (!std::isfinite(val.get<double>()))
        throw Error(where + " = " + val.dump() + ": " + std::string(key->key) +
                    " must be a finite number");
      found[key].push_back({k, val});
      continue;
    }
    const std::string text = val.get<std::string>();
    const MetadataReading r = ReadMetadataNumber(*key, text, loose ? "" : key->unit);
    if (r.value) {
      found[key].push_back({k, *r.value});
      continue;
    }
    if (loose && r.why.starts_with("no unit")) continue;  // MFPT's bearing.load = '25'
    if (!loose) throw Error(where + " = \"" + text + "\": " + r.why);
    NoteMetadataNotUsed(
        rec, {std::string(key->key), path, "variable " + k + " = \"" + text + "\"",
              r.why + "; for the record name it " + std::string(key->key) + " or write its unit"});
  }
  for (const auto& [key, list] : found) {
    std::vector<std::string> all, from;
    bool agree = true;
    for (const Found& f : list) {
      all.push_back(f.var + " = " +
                    (f.value.is_number()
                         ? FormatShortest(f.value.get<double>()) + " " + std::string(key->unit)
                         : f.value.dump()));
      from.push_back("variable " + f.var);
      agree &= f.value.is_number() && list.front().value.is_number()
                   ? std::abs(f.value.get<double>() - list.front().value.get<double>()) <=
                         1e-9 * std::abs(list.front().value.get<double>())  // rounding only
                   : f.value == list.front().value;
    }
    if (!agree) {
      rec.warnings.push_back(
          path + ": variables for " + std::string(key->key) + " disagree (" + List(all) + "); " +
          std::string(key->key) + " not set (give it in the manifest or with " +
          (key->flag.empty() ? "--set " + std::string(key->key) + "=" : std::string(key->flag)) +
          ")");
      continue;
    }
    const nlohmann::json& v = list.front().value;
    SetMetadata(rec, key->key,
                v.is_number() ? FormatShortest(v.get<double>()) : v.get<std::string>(),
                path + ": variable " + list.front().var);
    std::string src;
    for (const std::string& f : from) src += (src.empty() ? "" : "; ") + f;
    rec.attributes[std::string(key->key) + "_from"] = src;
  }
}

Record ReadMat(const std::string& path, const ImportOptions& options) {
  Record rec;
  rec.source_file = path;
  rec.source_format = "mat";
  Content content;
  std::vector<std::string> names;
  LoadContent(path, content, rec, names);
  for (auto& w : content.warnings) rec.warnings.push_back(path + ": " + w);
  rec.attributes["variables"] = content.scalars;
  ApplyStructMetadata(path, content, rec);
  ApplySpeed(path, content, rec);
  AddAllChannels(path, options, content, rec);
  ApplyUnitFields(path, content, rec);
  if (rec.channels.empty())
    throw Error(path + ": no numeric variable with 2 or more elements to import as a channel");
  return rec;
}

int SniffMat(std::span<const std::uint8_t> h, std::string_view ext) {
  auto starts = [&](const char* m) {
    std::size_t n = std::strlen(m);
    return h.size() >= n && std::memcmp(h.data(), m, n) == 0;
  };
  if (starts("MATLAB 5.0 MAT-file") || starts("MATLAB 7.3 MAT-file") ||
      starts("MATLAB 7.0 MAT-file"))
    return 100;
  if (h.size() >= 128 &&
      (std::memcmp(h.data() + 126, "IM", 2) == 0 || std::memcmp(h.data() + 126, "MI", 2) == 0) &&
      (h[124] == 0x00 || h[124] == 0x01 || h[124] == 0x02))
    return 80;  // v5 / v7.3 header with other text
  if (ext == ".mat") {
    // v4 has no magic: MOPT word (type) then rows, cols, imagf, namlen (LE or BE int32).
    if (h.size() >= 20) {
      for (bool be : {false, true}) {
        auto mopt = binary::Load<std::int32_t>(h.data(), be);
        auto rows = binary::Load<std::int32_t>(h.data() + 4, be);
        auto cols = binary::Load<std::int32_t>(h.data() + 8, be);
        auto imag = binary::Load<std::int32_t>(h.data() + 12, be);
        auto nlen = binary::Load<std::int32_t>(h.data() + 16, be);
        if (mopt >= 0 && mopt < 5000 && mopt % 10 <= 2 && rows >= 0 && cols >= 0 &&
            (imag == 0 || imag == 1) && nlen > 0 && nlen < 64)
          return 60;
      }
    }
    return 10;
  }
  return 0;
}

}  // namespace

namespace mat {
nlohmann::json ReadMatVariables(const std::string& path, std::vector<std::string>* warnings) {
  Record rec;
  Content content;
  std::vector<std::string> names;
  LoadContent(path, content, rec, names);
  nlohmann::json out = content.scalars;
  for (const Var& v : content.arrays) {
    nlohmann::json a = {{"dims", v.dims}, {"re", v.re}};
    if (v.complex) a["im"] = v.im;
    if (v.logical) a["logical"] = true;
    out[v.name] = a;
  }
  if (warnings) *warnings = content.warnings;
  return out;
}
}  // namespace mat

namespace {
std::unique_ptr<RecordSource> OpenMat(const std::string& path, const ImportOptions& options) {
  return WholeRecordSource(ReadMat(path, options), "mat");
}
}  // namespace

FormatReader MatFormat() { return FormatReader{"mat", {".mat"}, kMatRateUse, &SniffMat, &OpenMat}; }

}  // namespace roughvib::io
