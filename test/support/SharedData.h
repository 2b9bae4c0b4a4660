#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace hitmap::test {

// Path of a file under ../shared/data (the real maps and worlds beside the repository).
inline std::string sharedData(const std::string& relative) {
  return std::string(HITMAP_SHARED_DATA_DIR) + "/" + relative;
}

}  // namespace hitmap::test

// Skips the current test, naming the missing file, when ../shared/data is not beside the repository.
#define HITMAP_REQUIRE_SHARED_DATA(relative)                                                          \
  do {                                                                                                \
    if (!std::filesystem::exists(::hitmap::test::sharedData(relative)))                               \
      GTEST_SKIP() << "shared data not found: " << ::hitmap::test::sharedData(relative)               \
                   << " (the ../shared/data folder beside the repository is absent)";                 \
  } while (0)
