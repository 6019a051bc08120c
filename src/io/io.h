// Public header of the io library: the canonical record, the importers and atomic output files.
// It uses only common (order: cli -> report -> campaign -> study -> fit, sim, signal -> io ->
// model -> common). Every importer converts units through one table (units.h); the formats live
// in io/formats/, one reader each, registered in formats/registry.cpp.
#pragma once
#include "io/atomic_file.h"
#include "io/format.h"
#include "io/import.h"
#include "io/record.h"
#include "io/units.h"
