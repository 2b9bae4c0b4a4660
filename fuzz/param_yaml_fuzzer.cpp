// The parameter YAML (io::ParamTable::loadYaml) on the table `hitmap navigate` builds: the run configuration
// (map.*, controller.*, episode.*, ...) and every registered planner's keys under its prefix. A file the table
// accepts must survive the round trip: its listing() read back gives the same values.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "FuzzSupport.h"
#include "hitmap/navigation/RunConfig.h"
#include "hitmap/planners/Registry.h"

namespace {

struct Bound {
  hitmap::navigation::RunConfig config = hitmap::navigation::runProfile("sim");
  hitmap::io::ParamTable table;
  std::unique_ptr<hitmap::navigation::RunConfigBinding> binding;
  std::vector<std::unique_ptr<hitmap::planners::PlannerFactory>> factories;

  Bound() {
    binding = std::make_unique<hitmap::navigation::RunConfigBinding>(table, config);
    for (const std::string& name : hitmap::planners::plannerNames()) {
      factories.push_back(hitmap::planners::plannerFactory(name));
      factories.back()->bind(table, hitmap::navigation::plannerKeyPrefix(name));
    }
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bound b;  // fresh defaults per input, so that inputs do not depend on each other
  const std::string path = hitmap::fuzz::writeFile("params.yaml", data, size);
  try {
    b.table.loadYaml(path);
  } catch (const hitmap::Error&) {
    return 0;
  }
  b.binding->applyTo(b.config);
  const std::string listing = b.table.listing();
  (void)b.table.toJson().dump();
  Bound again;
  const std::string listed = hitmap::fuzz::writeFile("listing.yaml", listing);
  try {
    again.table.loadYaml(listed);
  } catch (const hitmap::Error& e) {
    std::fprintf(stderr, "listing() of an accepted file is refused: %s\n", e.what());
    std::abort();
  }
  for (const std::string& key : b.table.keys()) {
    if (b.table.value(key) != again.table.value(key)) {
      std::fprintf(stderr, "round trip changed %s: %s -> %s\n", key.c_str(), b.table.value(key).c_str(),
                   again.table.value(key).c_str());
      std::abort();
    }
  }
  return 0;
}
