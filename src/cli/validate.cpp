// `roughvib validate RECORD.h5`: checks a record file against the layout in
// data_schema/record.layout.json (compiled in) and reads it back (finite samples, dt > 0).
#include <memory>
#include <ostream>

#include "cli/commands.h"
#include "common/errors.h"
#include "common/text.h"
#include "io/hdf5_record.h"

namespace roughvib::cli {

void SetupValidate(CLI::App& app, const Streams& io) {
  auto file = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  CLI::App* sub = app.add_subcommand(
      "validate", "Check a record file (HDF5) against data_schema/record.layout.json");
  sub->add_option("file", *file, "Record file")->required()->check(CLI::ExistingFile);
  sub->add_flag("--json", *json, "JSON output: {file, valid, schema_version, problems}");
  sub->callback([file, json, io] {
    const auto problems = io::ValidateHdf5Record(*file, io::RecordLayout());
    if (*json) {
      *io.out << nlohmann::json{{"file", *file},
                                {"valid", problems.empty()},
                                {"schema_version", io::kRecordSchemaVersion},
                                {"problems", problems}}
                     .dump(2)
              << "\n";
    } else if (problems.empty()) {
      *io.out << PrintableText(*file) << ": valid " << io::kRecordSchema << " "
              << io::kRecordSchemaVersion << "\n";
    }
    if (!problems.empty()) {
      std::string all;
      for (const auto& p : problems) all += "\n  " + p;
      throw Error(*file + ": not a valid record (" + std::to_string(problems.size()) +
                  " problem(s)):" + all);
    }
  });
}

}  // namespace roughvib::cli
