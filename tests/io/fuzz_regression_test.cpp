// Inputs the fuzzers once crashed on (tests/fuzz/regressions/<reader>/): each must now end in
// a result or a roughvib::Error, never in another exception.
#include <filesystem>

#include "io/formats/readers.h"
#include "io/internal/text.h"
#include "test_util.h"

namespace roughvib::io {
namespace {

void Replay(const std::string& reader, const FormatReader& format) {
  const std::filesystem::path dir =
      std::filesystem::path(ROUGHVIB_SOURCE_DIR) / "tests/fuzz/regressions" / reader;
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().filename().string().front() == '.') continue;
    ++n;
    const std::string data = internal::ReadFile(e.path().string());
    for (int variant = 0; variant < 2; ++variant) {
      ImportOptions o;
      o.decimal_comma = variant == 1;
      o.resample = (data.size() & 1) != 0;
      o.rate_Hz = 1000;
      try {
        (void)test::ReadText(format, data, e.path().filename().string(), o);
      } catch (const roughvib::Error&) {
      } catch (const std::exception& x) {
        ADD_FAILURE() << e.path() << ": " << x.what();
      }
    }
  }
  std::cout << reader << ": " << n << " regression input(s) replayed\n";
}

TEST(FuzzRegression, Csv) { Replay("csv", CsvFormat()); }
TEST(FuzzRegression, Lvm) { Replay("lvm", LvmFormat()); }
TEST(FuzzRegression, Uff58) { Replay("uff", Uff58Format()); }

}  // namespace
}  // namespace roughvib::io
