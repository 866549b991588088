/// @file
/// The joint space of a robot as an OMPL space: RealVectorStateSpace bounded
/// by the joint limits, the scene as validity checker and a certified motion
/// validator (ShapeValidity::is_motion_valid), and a state
/// sampler seeded so that a plan is reproducible.
#pragma once

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "zpm/manifold/shape_validity.hpp"
#include "zpm/math/types.hpp"

namespace zpm {

inline Eigen::Map<const Eigen::VectorXd> as_vector(const ompl::base::State* state, int n) {
  return {state->as<ompl::base::RealVectorStateSpace::StateType>()->values, n};
}
inline Eigen::Map<Eigen::VectorXd> as_vector(ompl::base::State* state, int n) {
  return {state->as<ompl::base::RealVectorStateSpace::StateType>()->values, n};
}

/// OMPL calls a SpaceInformation's checkers from one planning thread, so each
/// owns one scratch Scratch; the scene itself is shared read-only.
class WorldValidityChecker : public ompl::base::StateValidityChecker {
 public:
  WorldValidityChecker(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const ShapeValidity> world);
  bool isValid(const ompl::base::State* state) const override;
  double clearance(const ompl::base::State* state) const override;
  const ShapeValidity& world() const { return *world_; }

 private:
  std::shared_ptr<const ShapeValidity> world_;
  std::unique_ptr<ShapeValidity::Scratch> query_;
};

class CertifiedMotionValidator : public ompl::base::MotionValidator {
 public:
  CertifiedMotionValidator(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const ShapeValidity> world);
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& last_valid) const override;

 private:
  std::shared_ptr<const ShapeValidity> world_;
  std::unique_ptr<ShapeValidity::Scratch> query_;
};

/// A set-up SpaceInformation for the scene's joints; its state samplers draw
/// from an RNG seeded with seed.
ompl::base::SpaceInformationPtr make_space_information(std::shared_ptr<const ShapeValidity> world,
                                                       std::uint_fast32_t seed);

/// zpm's problem in OMPL's terms: the tree's root, OMPL's start state, is the
/// goal shape; the acceptable start shapes (rows of starts) are a GoalStates.
/// Throws std::invalid_argument naming goal_shape or starts if not of the
/// space's dimension.
void define_problem(ompl::base::ProblemDefinition& problem, const Eigen::VectorXd& goal_shape,
                    const RowMatrix& starts);

}  // namespace zpm
