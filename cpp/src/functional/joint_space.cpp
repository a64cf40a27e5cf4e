#include "joint_space.hpp"

#include <atomic>
#include <cmath>
#include <memory>

#include <boost/math/constants/constants.hpp>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>

namespace legible::functional {
namespace ob = ompl::base;

namespace {

constexpr double kPi = boost::math::constants::pi<double>();

/// splitmix64: decorrelates the local seeds of successive samplers.
std::uint32_t mixSeed(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return static_cast<std::uint32_t>(x ^ (x >> 31));
}

// OMPL's samplers seed their RNG from a process-wide generator when constructed; these
// subclasses reseed it locally so that the draw sequence depends only on the user's seed.
class SeededRealVectorSampler : public ob::RealVectorStateSampler {
 public:
  SeededRealVectorSampler(const ob::StateSpace* space, std::uint32_t seed)
      : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

class SeededSO2Sampler : public ob::SO2StateSampler {
 public:
  SeededSO2Sampler(const ob::StateSpace* space, std::uint32_t seed) : ob::SO2StateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

/// A sampler allocator handing out seeds seed_0, seed_1, ... in allocation order.
struct SeedSequence {
  explicit SeedSequence(std::uint32_t seed) : base(static_cast<std::uint64_t>(seed) << 32) {}
  std::uint32_t next() { return mixSeed(base + counter++); }
  std::uint64_t base;
  std::atomic<std::uint64_t> counter{0};
};

}  // namespace

JointSpace::JointSpace(const RobotModel& robot, std::uint32_t seed) : dof_(robot.dof()) {
  for (const auto& joint : robot.joints()) continuous_.push_back(joint.type == JointType::Continuous);
  for (bool c : continuous_) compound_ = compound_ || c;
  auto seeds = std::make_shared<SeedSequence>(seed);
  auto real_sampler = [seeds](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededRealVectorSampler>(s, seeds->next());
  };
  auto so2_sampler = [seeds](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSO2Sampler>(s, seeds->next());
  };
  const auto& joints = robot.joints();
  if (!compound_) {
    auto rv = std::make_shared<ob::RealVectorStateSpace>(dof_);
    ob::RealVectorBounds bounds(dof_);
    for (int j = 0; j < dof_; ++j) {
      bounds.setLow(j, joints[j].lower);
      bounds.setHigh(j, joints[j].upper);
    }
    rv->setBounds(bounds);
    rv->setStateSamplerAllocator(real_sampler);
    space_ = rv;
    return;
  }
  auto compound = std::make_shared<ob::CompoundStateSpace>();
  for (int j = 0; j < dof_; ++j) {
    if (continuous_[j]) {
      auto so2 = std::make_shared<ob::SO2StateSpace>();
      so2->setStateSamplerAllocator(so2_sampler);
      compound->addSubspace(so2, 1.0);
    } else {
      auto line = std::make_shared<ob::RealVectorStateSpace>(1);
      line->setBounds(joints[j].lower, joints[j].upper);
      line->setStateSamplerAllocator(real_sampler);
      compound->addSubspace(line, 1.0);
    }
  }
  compound->lock();
  space_ = compound;
}

void JointSpace::toState(const Eigen::Ref<const Vector>& q, ob::State* state) const {
  if (!compound_) {
    double* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int j = 0; j < dof_; ++j) values[j] = q[j];
    return;
  }
  auto* cs = state->as<ob::CompoundState>();
  for (int j = 0; j < dof_; ++j) {
    if (continuous_[j]) {
      // [-pi, pi), the range SO2StateSpace::enforceBounds keeps.
      double a = std::remainder(q[j], 2.0 * kPi);
      if (a >= kPi) a -= 2.0 * kPi;
      cs->as<ob::SO2StateSpace::StateType>(j)->value = a;
    } else {
      cs->as<ob::RealVectorStateSpace::StateType>(j)->values[0] = q[j];
    }
  }
}

void JointSpace::fromState(const ob::State* state, Eigen::Ref<Vector> q) const {
  if (!compound_) {
    const double* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int j = 0; j < dof_; ++j) q[j] = values[j];
    return;
  }
  const auto* cs = state->as<ob::CompoundState>();
  for (int j = 0; j < dof_; ++j) {
    q[j] = continuous_[j] ? cs->as<ob::SO2StateSpace::StateType>(j)->value
                          : cs->as<ob::RealVectorStateSpace::StateType>(j)->values[0];
  }
}

void JointSpace::unwrapNear(const Eigen::Ref<const Vector>& reference, Eigen::Ref<Vector> q) const {
  if (!compound_) return;
  for (int j = 0; j < dof_; ++j) {
    if (continuous_[j]) q[j] = reference[j] + std::remainder(q[j] - reference[j], 2.0 * kPi);
  }
}

}  // namespace legible::functional
