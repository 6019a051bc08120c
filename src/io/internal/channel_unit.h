// A channel's unit as its file writes it, through the one unit table (io/units.h). Internal to
// roughvib_io: every importer sets its channels' units with this.
#pragma once
#include <string_view>

#include "io/record.h"

namespace roughvib::io::internal {

// What a channel whose unit is not in the table gets. Text formats (CSV, LVM, UFF58) keep the
// unit as written; binary formats (TDMS, MDF) leave it empty and warn.
enum class UnknownUnit { kKeepAsWritten, kLeaveEmpty };

// Sets ch.original_unit = `as_written` and, for a known unit, ch.unit, ch.si_scale and
// ch.si_offset from the table; for an unknown (or empty) one ch.unit follows `unknown` and the
// scale stays 1, offset 0. Does not touch the samples. Returns whether the unit is known.
bool SetChannelUnit(Channel& ch, std::string_view as_written, UnknownUnit unknown);

}  // namespace roughvib::io::internal
