// Record metadata by key, as files (`# load_N: 0.45`) and the CLI (`--load-N 0.45`) give it.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/record.h"

namespace roughvib::io {

// What happens when a key already holds a different value.
enum class MetadataConflict {
  kError,     // throw roughvib::Error naming both sources and values (the default)
  kOverride,  // the new value wins; the replaced one is kept in attributes["overridden"]
};

// Keys of the canonical record (anything else lands in record.attributes):
//   load_N, speed_m_s, spindle_rpm, rpm_channel, surface, slider_mass_kg, slider_width_m,
//   slider_height_m, gauge_model, gauge_range_m, gauge_resolution_m, gauge_bandwidth_Hz,
//   gauge_sensitivity_V_per_m.
const std::vector<std::string>& MetadataKeys();

// Sets `key` from text. `where` names the source ("run.csv:3", "--load-N"). Numeric keys must
// parse completely as finite numbers; a value already set to something different is a conflict.
// Throws roughvib::Error naming where, key and value.
void SetMetadata(Record& record, std::string_view key, std::string_view value,
                 const std::string& where, MetadataConflict conflict = MetadataConflict::kError);

// {"operating_point": {...}, "surface", "slider": {...}, "gauge": {...}, "source_file",
//  "attributes": {...}, "warnings": [...]}: absent optionals are left out.
nlohmann::json MetadataJson(const Record& record);

}  // namespace roughvib::io
