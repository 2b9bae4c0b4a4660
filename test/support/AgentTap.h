#pragma once

// A sim::Agent that runs a NavigationAgent and shows a test each frame's input and command (to record what the
// planner did, or to change the command: wheels that stop).

#include "hitmap/navigation/NavigationAgent.h"
#include "hitmap/sim/Episode.h"

namespace hitmap::test {

class AgentTap : public sim::Agent {
 public:
  explicit AgentTap(navigation::NavigationAgent& agent) : agent_(agent) {}
  sim::AgentCommand step(const sim::AgentInput& in) override {
    sim::AgentCommand c = agent_.step(in);
    afterStep(in, c);
    return c;
  }
  int currentSubmap() const override { return agent_.currentSubmap(); }
  bool startedSubmap() const override { return agent_.startedSubmap(); }

 protected:
  // After the agent's step: `command` is what the robot will be given.
  virtual void afterStep(const sim::AgentInput& in, sim::AgentCommand& command) = 0;
  const navigation::NavigationAgent& agent() const { return agent_; }

 private:
  navigation::NavigationAgent& agent_;
};

}  // namespace hitmap::test
