// `roughvib lcp FILE`: solves one LCP given in Siconos's .dat layout (for users debugging a
// contact set, and for tests). JSON keys status | z | w | pivots | residual are a contract.
#include <chrono>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>

#include "cli/commands.h"
#include "cli/output.h"
#include "common/binding.h"
#include "common/text.h"
#include "sim/lcp.h"
#include "sim/siconos_dat.h"

namespace roughvib::cli {

namespace {

struct LcpCliOptions {
  std::string file;
  bool json = false;
  std::string output;             // empty = standard output
  std::optional<int> max_pivots;  // absent: LcpOptions' budget, 50 n + 100
  double tolerance = sim::LcpOptions{}.tolerance;
  std::string pivot_rule = std::string(sim::LcpPivotRuleName(sim::LcpOptions{}.pivot_rule));
};

constexpr int kMaxTableRows = 20;

void PrintHuman(const LcpCliOptions& o, const sim::SiconosLcp& p, const sim::LcpResult& r,
                std::ostream& os) {
  os << "LCP " << PrintableText(o.file) << ": n = " << p.q.size() << " ("
     << sim::StorageName(p.storage) << " storage)\n"
     << "  status: " << sim::LcpStatusName(r.status) << " after " << r.pivots << " pivots, "
     << "residual " << FormatNumber(r.residual, 3) << " (tolerance " << FormatNumber(o.tolerance, 3)
     << ")\n"
     << "  pivot rule: " << o.pivot_rule << "; " << PrintableMessage(r.message) << "\n\n";
  Table t({"i", "z", "w = Mz + q", "q"},
          {Table::Align::kRight, Table::Align::kRight, Table::Align::kRight, Table::Align::kRight});
  const Eigen::Index n = p.q.size();
  for (Eigen::Index i = 0; i < n && i < kMaxTableRows; ++i)
    t.AddRow({std::to_string(i), FormatNumber(r.z(i), 10), FormatNumber(r.w(i), 10),
              FormatNumber(p.q(i), 10)});
  t.Print(os);
  if (n > kMaxTableRows) os << "(" << n - kMaxTableRows << " more rows; --json prints all)\n";
}

void RunLcp(const LcpCliOptions& o, const Streams& io) {
  const sim::SiconosLcp p = sim::ReadSiconosLcp(o.file);
  sim::LcpOptions so;
  so.max_pivots = o.max_pivots;
  so.tolerance = o.tolerance;
  so.pivot_rule = sim::LcpPivotRuleNames().Parse(o.pivot_rule, "--pivot-rule");
  const auto t0 = std::chrono::steady_clock::now();
  const sim::LcpResult r = sim::SolveLcp(p.M, p.q, so);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ostringstream text;
  if (o.json) {
    nlohmann::json j;
    j["status"] = std::string(sim::LcpStatusName(r.status));
    j["z"] = std::vector<double>(r.z.data(), r.z.data() + r.z.size());
    j["w"] = std::vector<double>(r.w.data(), r.w.data() + r.w.size());
    j["pivots"] = r.pivots;
    j["residual"] = r.residual;
    j["message"] = r.message;
    j["refactorizations"] = r.refactorizations;
    j["n"] = p.q.size();
    j["wall_s"] = wall_s;
    j["input"] = {{"file", o.file},
                  {"storage", std::string(sim::StorageName(p.storage))},
                  {"comment", p.comment}};
    j["options"] = {{"max_pivots", so.PivotBudget(p.q.size())},
                    {"tolerance", so.tolerance},
                    {"covering", "ones"},
                    {"pivot_rule", std::string(sim::LcpPivotRuleName(so.pivot_rule))},
                    {"restarted_lexicographic", r.restarted_lexicographic}};
    j["provenance"] = Provenance("lcp");
    text << j.dump(2) << "\n";
  } else {
    PrintHuman(o, p, r, text);
  }
  if (o.output.empty())
    *io.out << text.str();
  else
    WriteFileAtomic(o.output, text.str());
}

}  // namespace

void SetupLcp(CLI::App& app, const Streams& io) {
  auto opt = std::make_shared<LcpCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "lcp",
      "Solve one LCP (w = Mz + q, z >= 0, w >= 0, z.w = 0) from a Siconos .dat file by "
      "Lemke's method; exit code 0 whatever the status (solved | ray | max-pivots)");
  sub->add_option("FILE", opt->file,
                  "LCP in Siconos's .dat layout (n, storage, sizes, M column-major, q)")
      ->required();
  sub->add_flag("--json", opt->json, "Print one JSON object (status, z, w, pivots, residual, ...)");
  sub->add_option("-o,--output", opt->output, "Write to this file (atomically) instead of stdout");
  sub->add_option("--max-pivots", opt->max_pivots, "Pivot budget (default: 50 n + 100)")
      ->check(CLI::Validator(MustBePositive, "> 0"));
  sub->add_option("--tolerance", opt->tolerance,
                  "Acceptance tolerance on the relative residual |min(z, w)|_2 / |q|_2")
      ->check(CLI::Validator(MustBePositive, "> 0"));
  sub->add_option(
         "--pivot-rule", opt->pivot_rule,
         "Ties in the ratio test: largest-pivot (default; lexicographic restart if a basis "
         "repeats) or lexicographic")
      ->check(CLI::IsMember(sim::LcpPivotRuleNames().List()));
  sub->callback([opt, io] { RunLcp(*opt, io); });
}

}  // namespace roughvib::cli
