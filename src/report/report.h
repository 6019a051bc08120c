// Public header of the report library.
#pragma once
#include "report/sim_spectra.h"
#include "report/run_output.h"
#include "report/sweep.h"
