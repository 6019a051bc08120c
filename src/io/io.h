// Public header of the io library: the canonical record, the importers and atomic output files.
#pragma once
#include "io/atomic_file.h"
#include "io/format.h"
#include "io/record.h"
