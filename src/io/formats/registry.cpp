// Every reader, in the order DetectFormat tries them (the highest sniff score wins; the
// extension breaks ties). Add one line per reader.
#include "io/formats/readers.h"

namespace roughvib::io {

const std::vector<FormatReader>& Formats() {
  static const std::vector<FormatReader> formats = {
      Hdf5Format(), TdmsFormat(), MdfFormat(),   MatFormat(),
      WavFormat(),  LvmFormat(),  Uff58Format(), CsvFormat(),
  };
  return formats;
}

}  // namespace roughvib::io
