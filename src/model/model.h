// Public header of the model library: the closed-form models of the paper (Sections 2, 3, 6) and
// their validated parameters. The error types and the configuration machinery are in common/.
#pragma once
#include "model/closed_form.h"
#include "model/parameters.h"
