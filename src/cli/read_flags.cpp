#include "cli/read_flags.h"

#include "cli/output.h"

namespace roughvib::cli {

void AddReadFlags(CLI::App* sub, ReadFlags& f) {
  sub->add_option("--rate-Hz", f.rate_Hz,
                  "Sample rate [Hz] of a recording that stores no time base (CSV without a time "
                  "column or rate "
                  "line, headerless tables, MAT/TDMS/MDF without one); for MAT/TDMS/MDF it "
                  "overrides the file's rate")
      ->check(CLI::Validator(MustBePositive, "> 0"));
  sub->add_flag("--decimal-comma", f.decimal_comma, "Text files use ',' as the decimal mark");
  sub->add_flag(
      "--resample", f.resample,
      "Interpolate an irregular time column or timestamp channel onto a uniform grid (recorded)");
  sub->add_option(
      "--format", f.format,
      "Force a format instead of detecting it (csv, lvm, uff58, tdms, mat, mdf, wav, hdf5)");
  sub->add_option("--units", f.units, "Unit of channels whose file states none, e.g. um or g");
  sub->add_option(
         "--names", f.names,
         "Column names of a headerless table, one per column (units in brackets: 'gap [um]'); "
         "default col1..colN")
      ->delimiter(',');
}

}  // namespace roughvib::cli
