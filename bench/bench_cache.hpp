// vdem benchmarks — where a benchmark keeps what it deposits once and reuses: $VDEM_BENCH_CACHE,
// else <build>/bench-cache/ next to the build's bench/ folder (found from the running executable),
// so a benchmark started from anywhere, the source tree included, writes into the build tree.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace vdem::bench {

[[nodiscard]] inline std::filesystem::path cache_folder() {
  if (const char* c = std::getenv("VDEM_BENCH_CACHE"); c && *c) return c;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::canonical("/proc/self/exe", ec);
  return ec ? std::filesystem::path("bench-cache")
            : exe.parent_path().parent_path() / "bench-cache";
}

}  // namespace vdem::bench
