// The `hitmap` command line (DESIGN.md section 8). Exit codes: 0 the command did its job, 2 bad input or
// usage (one line on stderr naming the file, line or key), 1 an internal error.
#include <exception>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "CliSupport.h"
#include "hitmap/common/Error.h"

namespace {

const char* kUsage =
    "usage: hitmap <command> [args]\n"
    "commands:\n"
    "  world info WORLD [--cell-size M]     load a world and print its bounds and cell counts (JSON)\n"
    "  world render WORLD --out FILE.png    top-down picture of the ground truth\n"
    "  mapping-bench --world WORLD [--config FILE] [--set k=v]... --out DIR\n"
    "                                          local map vs OctoMap on the same frames (JSON)\n"
    "  query-bench --world WORLD --planners hitmap,PRM,RRT,... [--time S] [--runs N] --out DIR\n"
    "                                          HiTMap backtrace vs OMPL planners in an explored map (JSON)\n"
    "  navigate --world WORLD [--start X,Y[,YAW] --goal X,Y] [--planner NAME] [--config FILE] [--set k=v]...\n"
    "           [--seed N] [--max-frames N] --out DIR\n"
    "                                          one episode: summary.json, frames.csv, map.png, run.log (JSON)\n"
    "  bench EXPERIMENT.yaml --out DIR [--jobs N] [--shard K/N] [--db FILE.db]\n"
    "                                          a matrix of navigate runs: per-run folders, OMPL logs (JSON)\n"
    "  snapshot --world WORLD --pose X,Y,YAW [--config FILE] [--set k=v]... --out DIR\n"
    "                                          one sensing, the local map layers as PNG and JSON\n"
    "WORLD is a file (.world/.sdf, .yaml, .map, .pcd, .bt) or scene:NAME, optionally followed by\n"
    "?key=value&... loader parameters. 'hitmap <command> --help' for details.\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace hitmap::cli;
  const std::map<std::string, Command> commands = {{"world", &worldCommand}, {"snapshot", &snapshotCommand},
                                                     {"mapping-bench", &mappingBenchCommand},
                                                     {"query-bench", &queryBenchCommand},
                                                     {"navigate", &navigateCommand},
                                                     {"bench", &benchCommand}};
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::cout << kUsage;
    return args.empty() ? 2 : 0;
  }
  const auto it = commands.find(args[0]);
  if (it == commands.end()) {
    std::cerr << "hitmap: unknown command '" << args[0] << "' (hitmap --help lists the commands)\n";
    return 2;
  }
  try {
    return it->second(std::vector<std::string>(args.begin() + 1, args.end()));
  } catch (const UsageError& e) {
    std::cerr << "hitmap " << args[0] << ": " << e.what() << "\n";
    return 2;
  } catch (const hitmap::Error& e) {
    std::cerr << "hitmap " << args[0] << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "hitmap " << args[0] << ": internal error: " << e.what() << "\n";
    return 1;
  }
}
