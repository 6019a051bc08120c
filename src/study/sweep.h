// Parameter sweeps (issue 6): a grid of scenes, a base scene plus axes of `--set`-style key
// overrides, each grid point run through sim::Simulate and summarised like `simulate --json`.
// The sweep file: data_schema/sweep.schema.json; the result file: data_schema/sweep.md.
// Results depend only on the grid point, never on which thread or MPI rank ran it.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/progress.h"

#include "common/config_fwd.h"

namespace roughvib::study {

struct SweepAxis {
  std::string key;                     // scene key path, e.g. "load_N", "surface.seed"
  std::vector<nlohmann::json> values;  // scalars (numbers, strings, booleans), >= 1
};

struct SweepSpec {
  std::string file;              // the sweep file ("" if built in code)
  std::string scene_file;        // base scene, resolved against the sweep file's folder
  std::vector<std::string> set;  // overrides applied to every point, before the axes'
  std::vector<SweepAxis> axes;   // >= 1; the grid is their Cartesian product, last fastest
  std::string description;
  nlohmann::json source = nlohmann::json::object();  // the sweep file as read

  std::size_t points() const;
  // The axis indices of grid point `i` (row-major, last axis fastest).
  std::vector<std::size_t> Index(std::size_t i) const;
  // `set` followed by "key=value" for each axis at point `i` (value as JSON text).
  std::vector<std::string> Overrides(std::size_t i) const;
};

// Parses a sweep file strictly: unknown keys, wrong types, empty axes, duplicated axis keys
// are errors naming the file and key path (ConfigError). Does not read the scene.
SweepSpec ReadSweep(const std::string& path);
SweepSpec SweepFromJson(const nlohmann::json& j, const std::string& source);
// The sweep file's layout (data_schema/sweep.schema.json): parses and documents a SweepSpec.
const config::Binding<SweepSpec>& SweepBinding();

// One grid point's outcome.
struct SweepPoint {
  std::size_t index = 0;
  std::vector<std::string> overrides;
  std::string regime;
  std::int64_t impacts = 0;
  double max_penetration_m = 0;
  std::optional<double> impact_period_s, xdot_E_m_s;
  std::vector<double> peaks_xdot_Hz, peaks_phidot_Hz;  // largest first (RunSummaryJson)
  double wall_s = 0;       // whole point: scene build, simulation, spectra
  int rank = 0;            // MPI rank that ran it (0 without MPI)
  nlohmann::json summary;  // RunSummaryJson without wall_s (timing is kept apart)

  nlohmann::json ToJson() const;  // for gathering across MPI ranks
  static SweepPoint FromJson(const nlohmann::json& j);
};

struct SweepRunOptions {
  std::optional<int> threads;    // worker threads; absent: all cores
  int rank = 0;                  // recorded in SweepPoint::rank
  Progress* progress = nullptr;  // points done (null: silent)
};

// Reads and validates the scene of every grid point in `indices` (throws ConfigError naming the
// point and its overrides on the first invalid one), without simulating.
void CheckSweepScenes(const SweepSpec& spec);

// Runs the grid points `indices` on `options.threads` threads; returns them in `indices` order.
std::vector<SweepPoint> RunSweepPoints(const SweepSpec& spec,
                                       const std::vector<std::size_t>& indices,
                                       const SweepRunOptions& options = {});

}  // namespace roughvib::study
