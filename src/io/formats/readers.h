// The readers roughvib knows, one function per format (formats/<name>.cpp). The registry
// (formats/registry.cpp) lists them in the order they are tried. Readers with open_bytes (CSV,
// LVM, UFF58, TDMS, MDF) also read bytes in memory: the fuzz targets' entry.
#pragma once
#include <string>
#include <string_view>

#include "io/format.h"

namespace roughvib::io {

FormatReader CsvFormat();    // formats/csv.cpp: CSV/TSV text
FormatReader LvmFormat();    // formats/lvm.cpp: LabVIEW measurement text
FormatReader Uff58Format();  // formats/uff58.cpp: Universal File Format dataset 58 / 58b
FormatReader Hdf5Format();   // hdf5_record.cpp: roughvib's native record

// Binary formats (formats/tdms.cpp, mdf.cpp, mat.cpp, wav.cpp).
FormatReader TdmsFormat();  // NI TDMS (".tdms")
FormatReader MdfFormat();   // ASAM MDF 3.x / 4.x (".mdf", ".mf4", ".dat")
FormatReader MatFormat();   // MATLAB v4 / v5 / v7.3 (".mat"), via libmatio
FormatReader WavFormat();   // WAV / RIFX / RF64 / other libsndfile containers (".wav", ".w64", ...)

}  // namespace roughvib::io
