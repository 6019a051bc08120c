// Public header of the report library.
#pragma once
#include "study/sim_spectra.h"
#include "report/run_output.h"
#include "study/sweep.h"
