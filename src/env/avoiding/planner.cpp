// The OMPL translation unit of dpb::avoiding: RRT* in the end-effector's 3-D workspace.

#include <dpb/env/detail/avoiding_planner.hpp>
#include <dpb/detail/hash.hpp>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include <memory>
#include <mutex>

namespace dpb::detail {

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

Eigen::Vector3d position(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  return {v->values[0], v->values[1], v->values[2]};
}

void set_position(ob::State* s, const Eigen::Vector3d& p) {
  auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  for (int k = 0; k < 3; ++k) v->values[k] = p[k];
}

/// OMPL seeds every RNG it constructs from one process-wide generator, in construction order, so
/// with several threads the order (and the seeds) race. Each RNG that RRT* draws from is therefore
/// reseeded locally, from the run's own seed, right after construction.
std::uint_fast32_t derived_seed(std::uint64_t seed, std::uint64_t stream) {
  // splitmix64's output for the state of step stream + 1 from `seed`.
  const std::uint64_t z = dpb::detail::splitmix64_mix(seed + dpb::detail::splitmix64_increment * (stream + 1));
  return static_cast<std::uint_fast32_t>(z & 0xffffffffULL);
}

class seeded_sampler final : public ob::RealVectorStateSampler {
 public:
  seeded_sampler(const ob::StateSpace* space, std::uint_fast32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

class seeded_rrt_star final : public og::RRTstar {
 public:
  seeded_rrt_star(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : og::RRTstar(si) {
    rng_.setLocalSeed(seed);
  }
};

class clearance_checker final : public ob::StateValidityChecker {
 public:
  clearance_checker(const ob::SpaceInformationPtr& si, clearance_ref clearance, double threshold)
      : ob::StateValidityChecker(si), clearance_(clearance), threshold_(threshold) {}
  bool isValid(const ob::State* s) const override { return clearance_(position(s)) >= threshold_; }
  double clearance(const ob::State* s) const override { return clearance_(position(s)); }

 private:
  clearance_ref clearance_;
  double threshold_;
};

/// Motions checked by sphere tracing (segment_clear) instead of OMPL's fixed-resolution sampling,
/// so an accepted motion is clear everywhere, not only at the sampled states.
class sphere_tracing_validator final : public ob::MotionValidator {
 public:
  sphere_tracing_validator(const ob::SpaceInformationPtr& si, clearance_ref clearance, double margin,
                           double tolerance)
      : ob::MotionValidator(si), clearance_(clearance), margin_(margin), tolerance_(tolerance) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = segment_clear(clearance_, position(s1), position(s2), margin_, tolerance_);
    ++(ok ? valid_ : invalid_);
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    const Eigen::Vector3d a = position(s1), b = position(s2);
    const Eigen::Vector3d ab = b - a;
    const double length = ab.norm();
    double s = 0.0;
    double passed = 0.0;  // arc length of the last sample that met the state threshold
    while (true) {
      const Eigen::Vector3d q = length > 0.0 ? Eigen::Vector3d(a + (s / length) * ab) : a;
      const double c = clearance_(q);
      if (!(c >= margin_ + tolerance_)) break;
      passed = s;
      s += c - margin_;
      if (s >= length) {
        ++valid_;
        return true;
      }
    }
    const double t = length > 0.0 ? passed / length : 0.0;
    if (last_valid.first != nullptr) set_position(last_valid.first, a + t * ab);
    last_valid.second = t;
    ++invalid_;
    return false;
  }

 private:
  clearance_ref clearance_;
  double margin_;
  double tolerance_;
};

void quiet_ompl() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); });
}

}  // namespace

Eigen::Matrix3Xd rrt_star(const rrt_star_problem& problem, clearance_ref clearance, std::uint64_t seed) {
  quiet_ompl();
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  for (unsigned k = 0; k < 3; ++k) {
    bounds.setLow(k, problem.bounds.min()[k]);
    bounds.setHigh(k, problem.bounds.max()[k]);
  }
  space->setBounds(bounds);
  const std::uint_fast32_t sampler_seed = derived_seed(seed, 0);
  space->setStateSamplerAllocator([sampler_seed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<seeded_sampler>(s, sampler_seed);
  });

  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(
      std::make_shared<clearance_checker>(si, clearance, problem.margin + problem.tolerance));
  si->setMotionValidator(
      std::make_shared<sphere_tracing_validator>(si, clearance, problem.margin, problem.tolerance));
  si->setup();

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  {
    ob::ScopedState<ob::RealVectorStateSpace> start(space), goal(space);
    for (int k = 0; k < 3; ++k) {
      start[static_cast<unsigned>(k)] = problem.start[k];
      goal[static_cast<unsigned>(k)] = problem.goal[k];
    }
    pdef->setStartAndGoalStates(start, goal);
  }
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  objective->setCostThreshold(ob::Cost(0.0));  // never satisfied: always run the full budget
  pdef->setOptimizationObjective(objective);

  auto planner = std::make_shared<seeded_rrt_star>(si, derived_seed(seed, 1));
  planner->setNearestNeighbors<ompl::NearestNeighborsLinear>();
  planner->setRange(problem.range);
  planner->setGoalBias(problem.goal_bias);
  planner->setKNearest(true);
  planner->setDelayCC(true);
  planner->setProblemDefinition(pdef);
  planner->setup();

  ob::IterationTerminationCondition iterations(problem.iterations);
  const ob::PlannerStatus status = planner->solve(iterations);
  if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) return {};

  const auto& path = *pdef->getSolutionPath()->as<og::PathGeometric>();
  Eigen::Matrix3Xd vertices(3, static_cast<Eigen::Index>(path.getStateCount()));
  for (std::size_t i = 0; i < path.getStateCount(); ++i)
    vertices.col(static_cast<Eigen::Index>(i)) = position(path.getState(i));
  return vertices;
}

}  // namespace dpb::detail
