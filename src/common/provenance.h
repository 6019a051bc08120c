// Provenance carried by every output roughvib writes (docs/style.md, practice 11).
#pragma once
#include <string>

#include <nlohmann/json.hpp>

namespace roughvib {

// {"tool", "version", "git", "build_type", "command", "date_utc"}: what made a result.
nlohmann::json Provenance(const std::string& command);

}  // namespace roughvib
