// Campaign-level labels: what one spectrum cannot tell, the operating points together can.
//  - Structural lines: a line at the same frequency (within kStructuralTolerance) in at least
//    kStructuralMinRecords steady recordings, and in at least half of them, whose F / v_s spans
//    at least kStructuralMinSpan is
//    not roughness-induced: Eq. (40) has the roughness line proportional to F / (m v_s), so over
//    that span it would have moved by 20% or more. Such lines are labelled "structural" in every
//    recording that has them, and never the main peak; a recording whose main peak was one gets
//    the next by the record rule (signal::MainRoughnessPeak).
//  - Mains hum: lines at k x 50 Hz or k x 60 Hz (LabelMains, run first): a line counts when it
//    is at k x base within kMainsTolerance in at least half the steady recordings; a family needs
//    at least 2 members or the fundamental. Its lines are labelled "mains" in every recording
//    that has them (also over a spindle-order label, said in a warning), never the main peak,
//    and reported once for the campaign.
//  - The roughness law's signs: across each series the main peaks must rise with load and fall
//    with speed (d ln f / d ln F > 0, d ln f / d ln v_s < 0; Eq. (40): +1 and -1). A series whose
//    main peaks do not is named in a warning; when no series does, the campaign has no line that
//    follows the law and is not fitted (CampaignResult::fit_status says so).
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "campaign/manifest.h"
#include "campaign/record.h"
#include "campaign/results.h"
#include "fit/fit.h"

namespace roughvib::campaign {

inline constexpr double kStructuralTolerance = 0.005;  // relative: a mode shifts < 0.5% with load
// At least 3 and at least half of the steady recordings: a mode is there at every point, while
// in a bounce's dense forest of lines (the shipped campaign: ~20 lines in 50-1000 Hz per record)
// chance coincidences within 0.5% were seen in 3 of 9 recordings.
inline constexpr std::size_t kStructuralMinRecords = 3;
inline constexpr double kStructuralMinSpan = 1.2;  // max / min of F / v_s among them

// Mains tolerance: |f - k base| <= max(kMainsTolerance k base, kMainsSigmas frequency_sigma_Hz).
// A grid's frequency stays within +-0.2 Hz of 50 Hz (0.4%) in the worst excursions and within
// 0.1-0.2% in normal operation (ENTSO-E: +-0.2 Hz band, usually +-50 mHz); a record averages it
// over seconds, so 0.2% holds it. The peak's own sigma covers a short record whose line is
// located to a fraction of a bin only (kMainsSigmas = 3: 99.7% of a normal estimate). A
// roughness line that followed F / v_s would move 20% over kStructuralMinSpan, far outside.
inline constexpr double kMainsTolerance = 0.002;
inline constexpr double kMainsSigmas = 3.0;
inline constexpr double kMainsBases_Hz[] = {50.0, 60.0};

// Labels the mains family's lines "mains" in `records` (steady ones; "unknown" and "order-K"
// peaks) and re-selects main peaks that were one of them, saying so once in `warnings` (with
// every spindle order it relabelled, and a fundamental at the band's lower edge). None: no
// family.
std::optional<MainsFamily> LabelMains(const Campaign& campaign, std::vector<RecordResult>& records,
                                      std::vector<std::string>& warnings);

// Labels the structural lines in `records` (steady ones; "unknown" peaks only) and re-selects
// main peaks that were one of them, within the campaign's band, saying so in `warnings`.
// Returns the lines found.
std::vector<StructuralLine> LabelStructuralLines(const Campaign& campaign,
                                                 std::vector<RecordResult>& records,
                                                 std::vector<std::string>& warnings);

// Each series' d ln f / d ln x against the law's sign (LawCheck, results.h).
std::vector<LawCheck> CheckRoughnessLaw(const std::vector<fit::Series>& series);

}  // namespace roughvib::campaign
