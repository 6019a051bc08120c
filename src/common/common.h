// Public header of roughvib_common, the bottom of the dependency order
//   cli -> report -> campaign -> study -> fit, sim, signal -> io -> model -> common
// (src/CMakeLists.txt): what every module uses and none owns. It includes no other module.
//   errors.h        exceptions for bad input (file, field, value, what was expected)
//   config.h        strict JSON configuration files: keys, ranges, units, schema, docs
//   binding.h       Binding<T>: one description per config struct (parse, write, schema, docs);
//                   EnumNames<E>: one name table per enum
//   config_fwd.h    forward declarations of the two above, for headers that only name them
//   output.h        Description<T>: one description per output struct (cache entry, summary.json,
//                   results.h5 columns with their units, docs, a binding's walk)
//   format.h        numbers as text, one rule for every message, table, CSV and report
//   parallel.h      the thread pool: how many threads, how work is dealt, how errors come back
//   progress.h      the progress interface libraries report through (the CLI draws it)
//   provenance.h    what made a result (version, command, inputs), carried by every output
//   root_finding.h  bracketed scalar root finding (Brent-Dekker)
//   statistics.h    distribution functions (chi-square survival)
#pragma once
#include "common/binding.h"
#include "common/config.h"
#include "common/errors.h"
#include "common/format.h"
#include "common/output.h"
#include "common/parallel.h"
#include "common/progress.h"
#include "common/provenance.h"
#include "common/root_finding.h"
#include "common/statistics.h"
