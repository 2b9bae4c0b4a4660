#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>

#include "hitmap/common/Error.h"

namespace hitmap::test {

// The message of the hitmap::Error that f throws; records a test failure and returns "" when none is thrown.
template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const hitmap::Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a hitmap::Error";
  return "";
}

// Every part must occur in the message.
inline void expectContains(const std::string& message, std::initializer_list<std::string> parts) {
  for (const auto& part : parts)
    EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
}

// A fresh directory for the files one test writes, removed when the test ends.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    const std::string test = info ? std::string(info->test_suite_name()) + "_" + info->name() : "scratch";
    path_ = std::filesystem::path(testing::TempDir()) / ("hitmap_" + test + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  // Writes the bytes to a file in the directory and returns its path.
  std::string write(const std::string& name, const std::string& content) const {
    std::ofstream out(file(name), std::ios::binary);
    out << content;
    return file(name);
  }

 private:
  std::filesystem::path path_;
};

// Writes a file into one directory shared by the test program (made at the first call, removed at exit) and
// returns its path: for tests whose files outlive one test.
inline std::string writeProgramFile(const std::string& name, const std::string& content) {
  static const ScratchDir dir;
  return dir.write(name, content);
}

}  // namespace hitmap::test
