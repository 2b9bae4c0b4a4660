#pragma once

#include <stdexcept>
#include <string>

namespace hitmap {

// Bad input or misuse. The message names the file, line or key at fault, so the CLI can print it as is
// (exit code 2). Library code throws this instead of aborting; a runner records the failed run and goes on.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// "FILE: what" / "FILE:LINE: what", the one shape every loader uses for its messages.
std::string fileError(const std::string& file, const std::string& what);
std::string fileError(const std::string& file, int line, const std::string& what);

// A number as messages print it (ostream's default format: 5, 0.25, 1e-09, inf, nan).
std::string formatNumber(double value);

}  // namespace hitmap
