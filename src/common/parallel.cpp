#include "common/parallel.h"

#include <string>

#include "common/errors.h"

namespace roughvib {

int ThreadCount(std::optional<int> requested) {
  if (requested) {
    if (*requested < 1)
      throw Error("threads = " + std::to_string(*requested) + ": at least 1 thread is needed");
    return *requested;
  }
  const unsigned hc = std::thread::hardware_concurrency();
  return hc == 0 ? 1 : static_cast<int>(hc);
}

}  // namespace roughvib
