#include "hitmap/common/Error.h"

#include <sstream>

namespace hitmap {

std::string fileError(const std::string& file, const std::string& what) { return file + ": " + what; }

std::string fileError(const std::string& file, int line, const std::string& what) {
  return file + ":" + std::to_string(line) + ": " + what;
}

std::string formatNumber(double value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

}  // namespace hitmap
