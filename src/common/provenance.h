// Provenance carried by every output roughvib writes (docs/style.md, practice 11).
#pragma once
#include <string>

#include <nlohmann/json.hpp>

namespace roughvib {

// {"tool", "version", "git", "build_type", "command", "date_utc"}: what made a result.
nlohmann::json Provenance(const std::string& command);

// "roughvib 0.1.0 (GIT-DESCRIBE, BUILD-TYPE)" for --version, and the bare version "0.1.0". Only
// provenance.cpp sees version.h, which changes with every commit: its includers recompile then.
std::string VersionLine();
std::string VersionNumber();

}  // namespace roughvib
