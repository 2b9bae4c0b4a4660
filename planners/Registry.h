#pragma once

#include <memory>
#include <string>
#include <vector>

#include "hitmap/io/ParamTable.h"
#include "hitmap/planners/ExplorationPlanner.h"

namespace hitmap::planners {

// Makes one planner with its parameters: bind() exposes them in a ParamTable under a prefix (so that --config and
// --set reach them), make() builds a planner from the values bound.
class PlannerFactory {
 public:
  virtual ~PlannerFactory() = default;
  virtual void bind(io::ParamTable& table, const std::string& prefix) = 0;
  virtual std::unique_ptr<ExplorationPlanner> make() const = 0;
};

// Every planner by name, in one place (DESIGN 5.7). "ompl:<Name>" stands for any OMPL planner the ompl
// planner knows (listed as ompl:RRT etc.).
std::vector<std::string> plannerNames();
// Throws hitmap::Error naming the unknown planner and listing the known ones.
std::unique_ptr<PlannerFactory> plannerFactory(const std::string& name);
// plannerFactory(name)->make() with the default parameters.
std::unique_ptr<ExplorationPlanner> makePlanner(const std::string& name);

// The factory of a planner class P with a nested P::Params and a bindParams(table, prefix, P::Params&).
template <class P>
class ParamsFactory : public PlannerFactory {
 public:
  explicit ParamsFactory(typename P::Params params = {}) : params_(std::move(params)) {}
  void bind(io::ParamTable& table, const std::string& prefix) override { bindParams(table, prefix, params_); }
  std::unique_ptr<ExplorationPlanner> make() const override { return std::make_unique<P>(params_); }

 private:
  typename P::Params params_;
};

}  // namespace hitmap::planners
