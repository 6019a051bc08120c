// Factory of every format reader; formats/registry.cpp lists them in Formats().
#pragma once
#include "io/format.h"

namespace roughvib::io {

// Binary formats (formats/tdms.cpp, mdf.cpp, mat.cpp, wav.cpp).
FormatReader TdmsFormat();  // NI TDMS (".tdms")
FormatReader MdfFormat();   // ASAM MDF 3.x / 4.x (".mdf", ".mf4", ".dat")
FormatReader MatFormat();   // MATLAB v4 / v5 / v7.3 (".mat"), via libmatio
FormatReader WavFormat();   // WAV / RIFX / RF64 / other libsndfile containers (".wav", ".w64", ...)

}  // namespace roughvib::io
