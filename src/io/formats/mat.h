// MAT-file variables as libmatio reads them, flattened the way the importer names channels
// (structs "s.field", struct arrays "s(k).field", cells "c{k}"): scalars and strings as JSON
// values, arrays as {"dims": [...], "re": [...column-major...], "im": [...], "logical": true}.
// For `roughvib info` and tests; throws roughvib::Error like the importer.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace roughvib::io::mat {

nlohmann::json ReadMatVariables(const std::string& path,
                                std::vector<std::string>* warnings = nullptr);

}  // namespace roughvib::io::mat
