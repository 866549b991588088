#include "zpm/planning/ompl_space.hpp"
#include "zpm/math/checks.hpp"

#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalStates.h>

#include <utility>

namespace zpm {

namespace ob = ompl::base;

WorldValidityChecker::WorldValidityChecker(const ob::SpaceInformationPtr& si,
                                           std::shared_ptr<const ShapeValidity> world)
    : ob::StateValidityChecker(si), world_(std::move(world)), query_(world_->make_scratch()) {
  specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
}

bool WorldValidityChecker::isValid(const ob::State* state) const {
  return world_->is_valid(as_vector(state, world_->n_joints()), *query_);
}

double WorldValidityChecker::clearance(const ob::State* state) const {
  return world_->clearance(as_vector(state, world_->n_joints()), *query_);
}

CertifiedMotionValidator::CertifiedMotionValidator(const ob::SpaceInformationPtr& si,
                                                   std::shared_ptr<const ShapeValidity> world)
    : ob::MotionValidator(si), world_(std::move(world)), query_(world_->make_scratch()) {}

bool CertifiedMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  const int n = world_->n_joints();
  const bool valid = world_->is_motion_valid(as_vector(s1, n), as_vector(s2, n), *query_);
  valid ? ++valid_ : ++invalid_;
  return valid;
}

bool CertifiedMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                           std::pair<ob::State*, double>& last_valid) const {
  const int n = world_->n_joints();
  double fraction = 0.0;
  const bool valid = world_->is_motion_valid(as_vector(s1, n), as_vector(s2, n), *query_, &fraction);
  if (!valid) {
    last_valid.second = fraction;
    if (last_valid.first) si_->getStateSpace()->interpolate(s1, s2, fraction, last_valid.first);
  }
  valid ? ++valid_ : ++invalid_;
  return valid;
}

namespace {

class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

}  // namespace

ob::SpaceInformationPtr make_space_information(std::shared_ptr<const ShapeValidity> world, std::uint_fast32_t seed) {
  const int n = world->n_joints();
  auto space = std::make_shared<ob::RealVectorStateSpace>(n);
  ob::RealVectorBounds bounds(n);
  for (int j = 0; j < n; ++j) {
    bounds.setLow(j, world->joint_limits()(j, 0));
    bounds.setHigh(j, world->joint_limits()(j, 1));
  }
  space->setBounds(bounds);
  space->setStateSamplerAllocator(
      [seed](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, seed); });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<WorldValidityChecker>(si, world));
  si->setMotionValidator(std::make_shared<CertifiedMotionValidator>(si, world));
  si->setup();
  return si;
}

void define_problem(ob::ProblemDefinition& problem, const Eigen::VectorXd& goal_shape, const RowMatrix& starts) {
  const auto& si = problem.getSpaceInformation();
  const int n = static_cast<int>(si->getStateDimension());
  require_size("goal_shape", goal_shape.size(), n);
  require_shape("starts", starts.rows(), starts.cols(), starts.rows(), n);
  ob::ScopedState<> state(si);
  as_vector(state.get(), n) = goal_shape;
  problem.clearStartStates();
  problem.addStartState(state);
  auto goals = std::make_shared<ob::GoalStates>(si);
  for (Eigen::Index r = 0; r < starts.rows(); ++r) {
    as_vector(state.get(), n) = starts.row(r).transpose();
    goals->addState(state);
  }
  problem.setGoal(goals);
}

}  // namespace zpm
