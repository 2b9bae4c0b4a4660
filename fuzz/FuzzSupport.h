#pragma once

// Shared by the fuzz targets: the loaders take paths, so each input goes to a file in a per-process folder.
// hitmap::Error is the expected outcome for bad input and is swallowed; any other exception escapes to
// libFuzzer (reported as a crash), as do sanitizer reports, timeouts and allocations above -malloc_limit_mb.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "hitmap/common/Error.h"

namespace hitmap::fuzz {

inline const std::filesystem::path& workDir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d =
        std::filesystem::temp_directory_path() / ("hitmap_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::string writeFile(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path path = workDir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path.string();
}

inline std::string writeFile(const std::string& name, const std::string& text) {
  return writeFile(name, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
}

// Runs f; hitmap::Error is the loader refusing bad input, which is what we expect.
template <class F>
int expectErrorOnly(F&& f) {
  try {
    f();
  } catch (const hitmap::Error&) {
  }
  return 0;
}

}  // namespace hitmap::fuzz
