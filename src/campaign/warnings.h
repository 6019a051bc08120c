// The campaign's warnings as the user reads them (report.html, `analyze` on the terminal): every
// record's warnings (summary.json records[].warnings) and the campaign's (summary.json
// `warnings`), a warning that repeats per record given once. summary.json keeps every warning as
// it is; only the two readers' views are grouped, by this one function.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "campaign/analysis.h"

namespace roughvib::campaign {

// One recording's name as warnings may write it (the manifest's file, its resolved path) and
// its warnings.
struct RecordWarnings {
  std::string file, path;
  std::vector<std::string> warnings;
};

// Warnings that are the same once the recording's name and the numbers are taken out.
struct WarningGroup {
  // The shared text: the recording's name and the ": " after it taken out, each number that
  // differs across the group written "lo to hi" (its smallest and largest, as written).
  std::string text;
  std::vector<std::string> records;  // the recordings it came from, in campaign order ({}: none)
  std::size_t count = 0;             // warnings in the group (a repeat in one recording counts)
  std::string first;                 // the group's first warning, as written
  bool all_as_first = true;          // every warning of the group is `first`, letter for letter
};

// Groups `campaign_warnings` and each record's warnings by their text with the recording's name
// (file, path or the path's file name, at a word boundary) and the numbers taken out (a number:
// digits with an optional fraction and exponent, not preceded by a letter, digit or '_', so that
// "ch_1" or "x2" stay words). A campaign warning naming exactly one recording counts as that
// recording's; one naming none or several stays as it is and is grouped only with its exact
// repeats. Groups come in the order of their first warning: the records' in campaign order
// (what reading them said), then the campaign's. Pure: no I/O.
std::vector<WarningGroup> GroupWarnings(const std::vector<std::string>& campaign_warnings,
                                        const std::vector<RecordWarnings>& records);

// The line a reader shows for group `g` of a campaign of `total_records` recordings:
// "in 7 of 10 recordings (rec-01.csv, rec-02.csv, ...): <text>" (at most `listed` names, then
// "..."); a group whose warnings are all `first` (one warning, or its exact repeats), `first` as
// written; else from one recording "<file>: <text>"; from none, its text.
std::string WarningLine(const WarningGroup& g, std::size_t total_records, std::size_t listed = 5);

// GroupWarnings of R.warnings and every record's, as WarningLine gives them: what report.html
// and `analyze` show.
std::vector<std::string> CampaignWarningLines(const CampaignResult& R);

}  // namespace roughvib::campaign
