// One recording of a campaign, analysed: read, its operating point resolved against the manifest,
// the peak analysis of signal/record_peaks.h (the same `roughvib peaks` runs) with the campaign's
// settings, and the reduced plot data of the report. The result (RecordResult, results.h) is
// also the cache entry (RecordFields() writes and reads it).
#pragma once
#include "campaign/manifest.h"
#include "campaign/results.h"
#include "signal/record_peaks.h"

namespace roughvib::campaign {

// The campaign's settings as the record analysis's options at sample rate fs: the analysis band
// (its upper edge clipped to Nyquist), window and SNR threshold; the record analysis's defaults
// otherwise (signal/record_peaks.h).
signal::RecordPeakOptions PeakOptions(const CampaignAnalysis& analysis, double sample_rate_Hz);

// Reads and analyses one recording. Throws roughvib::Error naming the manifest entry (the file, a
// conflicting operating point, a channel that cannot be analysed).
// `flags`: roughvib analyze's reading flags, over the manifest's (EffectiveImport).
RecordResult AnalyseRecording(const Campaign& campaign, const CampaignRecording& recording,
                              const CampaignImport& flags = {});

}  // namespace roughvib::campaign
