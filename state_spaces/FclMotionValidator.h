#pragma once

#include <ompl/base/MotionValidator.h>

#include <memory>
#include <utility>

#include "hitmap/state_spaces/FclValidityChecker.h"

namespace hitmap::state_spaces {

// Motion validity on the local map with FCL (DESIGN 5.6), over the boxes of an FclValidityChecker.
//
// The straight motion s1 -> s2 is valid iff FclValidityChecker::motionIsValid: both ends in the window, the
// robot's disc swept along the segment (an fcl::Capsule of radius robot_radius_m lying in the plane z = 0)
// touches no NonTraversable box, and (unless optimistic) the centre's path touches no Unknown box (or the
// capsule none, when the map's unknown_inflated). Continuous, so no resolution to choose; every state of a
// valid motion is valid under the checker. lastValid: by bisection on the motion's length, to 2^-20 of it.
//
// Life cycle: shares the checker (and so its map and FCL tree), read-only; thread-safe like the checker.
class FclMotionValidator : public ompl::base::MotionValidator {
 public:
  // Throws hitmap::Error when checker is null.
  FclMotionValidator(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const FclValidityChecker> checker);
  FclMotionValidator(ompl::base::SpaceInformation* si, std::shared_ptr<const FclValidityChecker> checker);

  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& lastValid) const override;

  const FclValidityChecker& checker() const { return *checker_; }

 private:
  std::shared_ptr<const FclValidityChecker> checker_;
};

}  // namespace hitmap::state_spaces
