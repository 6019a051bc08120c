// Public header of the io library: the canonical record, the one reader interface and the
// importers, record metadata, atomic output files. It uses only common (order: cli -> report ->
// campaign -> study -> fit, sim, signal -> io -> model -> common). Every reader opens a file as a
// RecordSource (source.h: header, then samples whole or streamed) with one set of options
// (options.h) and converts units through one table (units.h); the formats live in io/formats/,
// one reader each, registered in formats/registry.cpp.
#pragma once
#include "io/atomic_file.h"
#include "io/format.h"
#include "io/import.h"
#include "io/metadata.h"
#include "io/options.h"
#include "io/record.h"
#include "io/source.h"
#include "io/units.h"
