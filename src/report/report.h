// Public header of the report library.
#pragma once
#include "report/sim_spectra.h"
