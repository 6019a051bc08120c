// Public header of the model library: closed-form models of the paper, their validated
// parameters, the strict configuration-file machinery and the error types.
#pragma once
#include "model/closed_form.h"
#include "model/config.h"
#include "model/errors.h"
#include "model/parameters.h"
#include "model/provenance.h"
#include "model/version.h"
