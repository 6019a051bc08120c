// `roughvib sweep SWEEP.json -o SWEEP.h5 [--threads N] [--json]`: runs a grid of scenes (issue 6).
// On one machine the grid points run on threads; launched by mpirun (OpenMPI) the points are
// dealt to the ranks (point i to rank i mod size), each rank runs its share on threads, and rank
// 0 gathers every point and alone writes the one result file, atomically. The result is the same
// file whatever the thread or rank count, apart from timings and provenance (/timing, @provenance).
// Without mpirun the binary never initialises MPI.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#ifdef ROUGHVIB_HAVE_MPI
#include <mpi.h>
#endif

#include "cli/commands.h"
#include "cli/output.h"
#include "cli/progress.h"
#include "common/config.h"
#include "common/errors.h"
#include "common/parallel.h"
#include "common/text.h"
#include "report/sweep_file.h"
#include "study/run_summary.h"
#include "study/sweep.h"

namespace roughvib::cli {
namespace {

struct SweepOptions {
  std::string sweep, output;
  std::optional<int> threads;  // default: all cores (under mpirun: cores / ranks per node)
  bool json = false;
};

// Set by mpirun/mpiexec (OpenMPI, PMIx, MPICH's PMI) in every rank's environment.
bool LaunchedByMpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

int EnvInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v ? std::max(1, std::atoi(v)) : fallback;
}

// MPI for the lifetime of one sweep; MPI_Finalize also when the sweep throws.
class Mpi {
 public:
  Mpi() {
#ifndef ROUGHVIB_HAVE_MPI
    // Each rank would run the whole grid and write the same file: refuse instead.
    if (LaunchedByMpirun())
      throw Error(
          "sweep: launched by mpirun, but this roughvib was built without MPI (install "
          "libopenmpi-dev "
          "and rebuild), or run it without mpirun to use threads");
#else
    if (!LaunchedByMpirun()) return;
    int provided = 0;
    // Worker threads never call MPI; only the main thread does (gather after the join).
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    active_ = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
#endif
  }
  ~Mpi() {
#ifdef ROUGHVIB_HAVE_MPI
    if (active_) MPI_Finalize();
#endif
  }
  bool active() const { return active_; }
  int rank() const { return rank_; }
  int size() const { return size_; }

  // Gathers one string per rank on rank 0 (empty vector elsewhere).
  std::vector<std::string> Gather(const std::string& mine) const {
    if (!active_) return {mine};
#ifdef ROUGHVIB_HAVE_MPI
    int len = static_cast<int>(mine.size());
    std::vector<int> lens(rank_ == 0 ? size_ : 0), offs(rank_ == 0 ? size_ : 0);
    MPI_Gather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::string all;
    if (rank_ == 0) {
      long total = 0;
      for (int r = 0; r < size_; ++r) {
        offs[r] = static_cast<int>(total);
        total += lens[r];
      }
      if (total > 2147483647L) throw Error("sweep: gathered results exceed 2 GiB; split the sweep");
      all.resize(static_cast<std::size_t>(total));
    }
    MPI_Gatherv(mine.data(), len, MPI_CHAR, all.data(), lens.data(), offs.data(), MPI_CHAR, 0,
                MPI_COMM_WORLD);
    std::vector<std::string> out;
    for (int r = 0; rank_ == 0 && r < size_; ++r) out.push_back(all.substr(offs[r], lens[r]));
    return out;
#else
    return {mine};
#endif
  }

 private:
  bool active_ = false;
  int rank_ = 0, size_ = 1;
};

void RunSweep(const SweepOptions& o, const Streams& io) {
  const auto t0 = std::chrono::steady_clock::now();
  Mpi mpi;
  const study::SweepSpec spec = study::ReadSweep(o.sweep);
  // Every rank checks every point's scene: bad input fails everywhere alike, before any run.
  study::CheckSweepScenes(spec);
  const std::size_t n = spec.points();
  std::vector<std::size_t> mine;
  for (std::size_t i = static_cast<std::size_t>(mpi.rank()); i < n;
       i += static_cast<std::size_t>(mpi.size()))
    mine.push_back(i);
  study::SweepRunOptions ro;
  ro.rank = mpi.rank();
  // Under mpirun the cores of a node are shared by its ranks.
  ro.threads = o.threads ? *o.threads
                         : (mpi.active() ? std::max(1, ThreadCount(std::nullopt) /
                                                           EnvInt("OMPI_COMM_WORLD_LOCAL_SIZE", 1))
                                         : ThreadCount(std::nullopt));
  const auto progress = ProgressFor(io, !o.json && mpi.rank() == 0);
  ro.progress = progress.get();
  // A rank that fails reports its error through the gather, so no rank waits forever.
  nlohmann::json mine_json;
  try {
    nlohmann::json pts = nlohmann::json::array();
    for (const auto& p : study::RunSweepPoints(spec, mine, ro)) pts.push_back(p.ToJson());
    mine_json = {{"rank", mpi.rank()}, {"threads", *ro.threads}, {"points", pts}};
  } catch (const std::exception& e) {
    if (!mpi.active()) throw;
    mine_json = {{"rank", mpi.rank()}, {"error", e.what()}};
  }
  const std::vector<std::string> gathered = mpi.Gather(mine_json.dump());
  if (mpi.rank() != 0) return;
  std::vector<study::SweepPoint> points(n);
  nlohmann::json threads = nlohmann::json::array();
  for (const auto& s : gathered) {
    const nlohmann::json j = config::ParseJson(s, "sweep: a rank's results");
    if (j.contains("error"))
      throw RunFailed(o.sweep + ": rank " + j["rank"].dump() + ": " +
                      j["error"].get<std::string>());
    threads.push_back(j["threads"]);
    for (const auto& p : j["points"]) {
      study::SweepPoint sp = study::SweepPoint::FromJson(p);
      points.at(sp.index) = std::move(sp);
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report::SweepFileInfo info;
  info.provenance = Provenance("sweep");
  info.provenance["sweep_file"] = o.sweep;
  info.provenance["scene_file"] = spec.scene_file;
  info.provenance["mpi"] = mpi.active();
  info.provenance["ranks"] = mpi.size();
  info.provenance["threads_per_rank"] = threads;
  info.provenance["wall_s"] = wall;
  // Seeds of the base scene; swept seeds are in /axes.
  info.provenance["seeds"] = study::SceneSeeds(config::ReadJsonFile(spec.scene_file));
  report::WriteSweepHdf5(o.output, spec, points, info);
  nlohmann::json regimes = nlohmann::json::object();
  long impacts = 0;
  for (const auto& p : points) {
    regimes[p.regime] = regimes.value(p.regime, 0) + 1;
    impacts += p.impacts;
  }
  if (o.json) {
    nlohmann::json j = {{"points", n},         {"output", o.output},
                        {"ranks", mpi.size()}, {"threads_per_rank", threads},
                        {"wall_s", wall},      {"regimes", regimes},
                        {"impacts", impacts},  {"provenance", info.provenance}};
    *io.out << j.dump(2) << "\n";
    return;
  }
  *io.out << "Sweep " << PrintableText(o.sweep) << ": " << n << " grid points of "
          << PrintableText(spec.scene_file) << " on " << mpi.size()
          << (mpi.size() == 1 ? " process" : " MPI ranks") << " x " << *ro.threads << " threads, "
          << FormatNumber(wall, 3) << " s wall -> " << PrintableText(o.output) << "\n";
  std::vector<std::string> heads;
  for (const auto& a : spec.axes) heads.push_back(a.key);
  for (const char* h : {"regime", "impacts", "peak xdot Hz", "peak phidot Hz", "wall s"})
    heads.push_back(h);
  Table t(heads);
  for (const auto& p : points) {
    std::vector<std::string> row;
    const auto idx = spec.Index(p.index);
    for (std::size_t k = 0; k < spec.axes.size(); ++k) {
      const auto& v = spec.axes[k].values[idx[k]];
      row.push_back(v.is_string() ? v.get<std::string>() : v.dump());
    }
    row.push_back(p.regime);
    row.push_back(std::to_string(p.impacts));
    row.push_back(p.peaks_xdot_Hz.empty() ? "-" : FormatNumber(p.peaks_xdot_Hz[0], 5));
    row.push_back(p.peaks_phidot_Hz.empty() ? "-" : FormatNumber(p.peaks_phidot_Hz[0], 5));
    row.push_back(FormatNumber(p.wall_s, 3));
    t.AddRow(row);
  }
  t.Print(*io.out);
}

}  // namespace

void SetupSweep(CLI::App& app, const Streams& io) {
  auto opt = std::make_shared<SweepOptions>();
  CLI::App* sub = app.add_subcommand("sweep",
                                     "Run a grid of scenes (base scene x axes of key overrides); "
                                     "threads, or MPI ranks under mpirun");
  sub->add_option("sweep", opt->sweep, "Sweep file (data_schema/sweep.schema.json)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", opt->output,
                  "Result file (.h5; data_schema/sweep.md), written atomically by rank 0")
      ->required();
  sub->add_option(
         "--threads", opt->threads,
         "Worker threads per process (default: all cores; under mpirun, cores / ranks per node)")
      ->check(CLI::Range(1, 4096));
  sub->add_flag("--json", opt->json, "Print a JSON summary");
  sub->callback([opt, io] { RunSweep(*opt, io); });
}

}  // namespace roughvib::cli
