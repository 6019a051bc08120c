// `roughvib schema NAME`: prints the JSON Schema generated from the same description that drives
// the parser, so data_schema/ can never drift from the code (a test compares them).
#include <memory>
#include <ostream>

#include "cli/commands.h"
#include "fit/fit.h"
#include "common/binding.h"
#include "common/errors.h"
#include "common/binding.h"
#include "model/model.h"
#include "campaign/manifest.h"
#include "sim/scene.h"

namespace roughvib::cli {

void SetupSchema(CLI::App& app, const Streams& io) {
  auto name = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand("schema", "Print the JSON Schema of an input file layout");
  sub->add_option("name", *name, "Layout: params, scene, series, fitspec, campaign")
      ->required()
      ->check(CLI::IsMember({"params", "scene", "series", "fitspec", "campaign"}));
  sub->callback([name, io] {
    if (*name == "params") *io.out << model::ParametersJsonSchema().dump(2) << "\n";
    if (*name == "scene") *io.out << sim::SceneJsonSchema().dump(2) << "\n";
    if (*name == "series") *io.out << fit::SeriesBinding().Spec().JsonSchema().dump(2) << "\n";
    if (*name == "fitspec") *io.out << fit::FitSpecBinding().Spec().JsonSchema().dump(2) << "\n";
    if (*name == "campaign") *io.out << campaign::CampaignBinding().Spec().JsonSchema().dump(2) << "\n";
  });
}

}  // namespace roughvib::cli
