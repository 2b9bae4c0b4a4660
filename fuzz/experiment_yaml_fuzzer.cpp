// Experiment files (bench::loadExperiment, then expandMatrix and validateMatrix). Validation builds a navigation
// agent per planner and parameter set and loads every world; it runs only for inputs that stay small (a few
// runs, procedural scenes without options, no numbers beyond +-1000), so that an input cannot legitimately ask
// for a huge map or a long list of worlds to load. Files the input names resolve against the temp folder.
#include <cmath>
#include <cstdlib>
#include <string>

#include "FuzzSupport.h"
#include "hitmap/bench/Experiment.h"
#include "hitmap/bench/RunMatrix.h"

namespace {

bool smallValue(const std::string& v) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  return end == v.c_str() || !std::isfinite(x) || std::fabs(x) <= 1000.0;
}

bool cheapToValidate(const hitmap::bench::Experiment& e, const hitmap::bench::RunMatrix& m) {
  if (m.runs.size() > 8) return false;
  for (const auto& r : m.runs)
    if (r.world_uri.rfind("scene:", 0) != 0 || r.world_uri.find('?') != std::string::npos) return false;
  for (const auto& w : e.worlds)
    if (!w.scen.empty()) return false;
  for (const auto& [k, v] : e.sets)
    if (!smallValue(v)) return false;
  for (const auto& p : e.planners)
    for (const auto& [k, v] : p.sets)
      if (!smallValue(v)) return false;
  for (const auto& axis : e.grid)
    for (const auto& v : axis.values)
      if (!smallValue(v)) return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = hitmap::fuzz::writeFile("experiment.yaml", data, size);
  return hitmap::fuzz::expectErrorOnly([&] {
    const hitmap::bench::Experiment e = hitmap::bench::loadExperiment(path);
    const hitmap::bench::RunMatrix m = hitmap::bench::expandMatrix(e);
    if (cheapToValidate(e, m)) hitmap::bench::validateMatrix(e, m);
  });
}
