#include "hitmap/state_spaces/FclMotionValidator.h"

#include <ompl/base/SpaceInformation.h>

#include "hitmap/common/Error.h"
#include "hitmap/state_spaces/LocalMapSpace.h"

namespace hitmap::state_spaces {

namespace {

std::shared_ptr<const FclValidityChecker> checked(std::shared_ptr<const FclValidityChecker> checker) {
  if (!checker) throw Error("FclMotionValidator: no FclValidityChecker (null pointer)");
  return checker;
}

constexpr int kBisectionSteps = 20;

}  // namespace

FclMotionValidator::FclMotionValidator(const ompl::base::SpaceInformationPtr& si,
                                       std::shared_ptr<const FclValidityChecker> checker)
    : FclMotionValidator(si.get(), std::move(checker)) {}

FclMotionValidator::FclMotionValidator(ompl::base::SpaceInformation* si,
                                       std::shared_ptr<const FclValidityChecker> checker)
    : ompl::base::MotionValidator(si), checker_(checked(std::move(checker))) {}

bool FclMotionValidator::checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const {
  const bool ok = checker_->motionIsValid(positionOf(s1), positionOf(s2));
  (ok ? valid_ : invalid_)++;
  return ok;
}

bool FclMotionValidator::checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                                     std::pair<ompl::base::State*, double>& lastValid) const {
  const Vec2 a = positionOf(s1), b = positionOf(s2);
  if (checker_->motionIsValid(a, b)) {
    ++valid_;
    return true;
  }
  ++invalid_;
  // The swept disc only grows with t, so validity of a -> a + t (b - a) is monotone in t.
  double lo = 0.0, hi = 1.0;
  if (checker_->isValid(a)) {
    for (int k = 0; k < kBisectionSteps; ++k) {
      const double mid = 0.5 * (lo + hi);
      (checker_->motionIsValid(a, a + mid * (b - a)) ? lo : hi) = mid;
    }
  }
  lastValid.second = lo;
  if (lastValid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, lo, lastValid.first);
  return false;
}

}  // namespace hitmap::state_spaces
