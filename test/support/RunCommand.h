#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace hitmap::test {

// A scratch directory for one test program, made once: <tmp>/hitmap_<name>_<pid> (the pid keeps parallel runs of
// the same program apart).
inline std::filesystem::path scratchDirectory(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("hitmap_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
  // The last non-empty line of stdout (where commands print their JSON).
  std::string lastLine() const {
    std::istringstream in(out);
    std::string line, last;
    while (std::getline(in, line))
      if (!line.empty()) last = line;
    return last;
  }
};

inline std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs the hitmap CLI with the arguments (no shell interpretation of them) and captures its outputs.
inline CommandResult runHitmap(const std::vector<std::string>& args) {
  const auto dir = std::filesystem::temp_directory_path();
  static int counter = 0;
  const std::string err_path = (dir / ("hitmap_cli_err_" + std::to_string(::getpid()) + "_" +
                                       std::to_string(counter++) + ".txt")).string();
  std::string cmd = shellQuote(HITMAP_CLI_PATH);
  for (const auto& a : args) cmd += " " + shellQuote(a);
  cmd += " 2> " + shellQuote(err_path) + " < /dev/null";
  CommandResult r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream err(err_path);
  r.err.assign(std::istreambuf_iterator<char>(err), std::istreambuf_iterator<char>());
  std::filesystem::remove(err_path);
  return r;
}

}  // namespace hitmap::test
