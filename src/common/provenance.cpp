#include "common/provenance.h"

#include <chrono>
#include <ctime>

#include "common/version.h"

namespace roughvib {

nlohmann::json Provenance(const std::string& command) {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return {{"tool", "roughvib"},       {"version", kVersion}, {"git", kGitDescribe},
          {"build_type", kBuildType}, {"command", command},  {"date_utc", stamp}};
}

std::string VersionLine() {
  return std::string("roughvib ") + kVersion + " (" + kGitDescribe + ", " + kBuildType + ")";
}

std::string VersionNumber() { return kVersion; }

}  // namespace roughvib
