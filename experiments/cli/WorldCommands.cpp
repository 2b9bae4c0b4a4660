// `hitmap world info` and `hitmap world render`.
#include <algorithm>
#include <filesystem>
#include <iostream>

#include "CliSupport.h"
#include "hitmap/common/Error.h"
#include "hitmap/world/WorldLoader.h"
#include "hitmap/world/WorldRenderer.h"

namespace hitmap::cli {

namespace {

const char* kWorldUsage =
    "usage: hitmap world info WORLD [--cell-size M] [--scen FILE.scen]\n"
    "       hitmap world render WORLD --out FILE.png [--pixels-per-m P] [--cell-size M] [--scen FILE.scen --query K]\n"
    "--cell-size sets the size of a Moving AI map cell (same as WORLD?cell_size=M).\n"
    "--scen loads a Moving AI scenario file for the map; render draws query K (default 0) as start/goal.\n";

// WORLD with --cell-size folded into its options.
std::string worldUri(const Args& args) {
  if (args.positionals().size() != 2) throw UsageError("expected one WORLD argument (hitmap world --help)");
  std::string uri = args.positionals()[1];
  if (args.has("--cell-size")) {
    const double cell = args.getDouble("--cell-size", 1.0);
    uri += (uri.find('?') == std::string::npos ? "?" : "&") + std::string("cell_size=") + std::to_string(cell);
  }
  return uri;
}

nlohmann::json describe(const world::World& w) {
  const Bounds2 b = w.bounds();
  nlohmann::json first = nullptr;
  if (!w.queries().empty()) {
    const auto& q = w.queries().front();
    first = {{"start", {q.start.x(), q.start.y(), q.start_yaw}},
             {"goal", {q.goal.x(), q.goal.y()}},
             {"optimal_length_m", q.optimal_length_m}};
  }
  const std::size_t blocked = w.blockedCellCount();
  return {{"name", w.name()},
          {"source", w.source()},
          {"bounds", {{"min_x", b.min_x}, {"max_x", b.max_x}, {"min_y", b.min_y}, {"max_y", b.max_y}}},
          {"resolution", w.resolution()},
          {"size_x", w.sizeX()},
          {"size_y", w.sizeY()},
          {"cells", w.cellCount()},
          {"blocked_cells", blocked},
          {"free_cells", w.cellCount() - blocked},
          {"void_cells", w.voidCellCount()},
          {"step_max_m", w.stepMax()},
          {"min_ground_m", w.minGround()},
          {"max_top_m", w.maxTop()},
          {"queries", w.queries().size()},
          {"memory_bytes", w.memoryBytes()},
          {"warnings", w.warnings()},
          {"first_query", first}};
}

}  // namespace

world::World loadWorldWithQueries(const Args& args, const std::string& uri) {
  world::World w = world::loadWorld(uri);
  if (!args.has("--scen")) {
    if (args.has("--query")) throw UsageError("--query needs --scen");
    return w;
  }
  std::string path;
  Options options;
  world::splitUri(uri, path, options);
  const double cell_size = options.getDouble("cell_size", 1.0);
  auto queries = world::loadMovingAiScenarios(args.get("--scen"), w, cell_size);
  const double k = args.getDouble("--query", 0.0);
  if (k < 0 || k != static_cast<double>(static_cast<long>(k)) || k >= static_cast<double>(queries.size()))
    throw Error(args.get("--scen") + ": --query " + args.get("--query") + " is not a scenario line (file has " +
                std::to_string(queries.size()) + ", counted from 0)");
  std::rotate(queries.begin(), queries.begin() + static_cast<long>(k), queries.begin() + static_cast<long>(k) + 1);
  w.queries() = std::move(queries);
  return w;
}


int worldCommand(const std::vector<std::string>& argv) {
  const Args args(argv, {"--help"});
  if (args.has("--help")) {
    std::cout << kWorldUsage;
    return 0;
  }
  if (args.positionals().empty()) throw UsageError("expected a verb: info or render (hitmap world --help)");
  const std::string& verb = args.positionals()[0];
  if (verb == "info") {
    args.requireKnown({"--cell-size", "--scen"});
    const world::World w = loadWorldWithQueries(args, worldUri(args));
    for (const auto& warning : w.warnings()) std::cerr << "warning: " << warning << "\n";
    printJson(describe(w));
    return 0;
  }
  if (verb == "render") {
    args.requireKnown({"--cell-size", "--out", "--pixels-per-m", "--scen", "--query"});
    const std::string out = args.require("--out");
    const double ppm = args.getDouble("--pixels-per-m", 20.0);
    if (!(ppm > 0.0)) throw UsageError("--pixels-per-m must be positive");
    const world::World w = loadWorldWithQueries(args, worldUri(args));
    for (const auto& warning : w.warnings()) std::cerr << "warning: " << warning << "\n";
    const auto parent = std::filesystem::path(out).parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent))
      throw Error(out + ": output directory does not exist");
    world::renderWorldPng(w, out, ppm);
    nlohmann::json j = describe(w);
    j["png"] = out;
    printJson(j);
    return 0;
  }
  throw UsageError("unknown world verb '" + verb + "' (expected info or render; hitmap world --help)");
}

}  // namespace hitmap::cli
