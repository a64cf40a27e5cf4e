// ChompOptions::on_iteration (chomp_solver.hpp): called once per accepted step with U and the
// term values cost_history records; returning false ends the solve with PlanStatus::Stopped and
// no restart; with the fixed step of Eq. 4.12 on the smoothness prior alone each step shrinks
// the residual by the same factor, so the reported residuals decrease.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "legible/robot/builtin_robots.hpp"
#include "legible/chomp/chomp_solver.hpp"
#include "legible/chomp/trajectory_init.hpp"

namespace legible {
namespace {

ChompProblem bumpedProblem() {
  Vector s(2), e(2);
  s << -1.0, 0.0;
  e << 1.0, 0.0;
  ChompProblem p;
  p.robot = robots::pointRobot(2);
  p.initial = straightLine(s, e, 30);
  for (int i = 1; i + 1 < 30; ++i) p.initial(i, 1) = 0.5 * std::sin(M_PI * i / 29.0);
  return p;
}

TEST(ChompIterationObserver, SeesEveryAcceptedIteration) {
  std::vector<IterationInfo> seen;
  ChompOptions o;
  o.max_iterations = 25;
  o.step_control = StepControl::Fixed;
  o.on_iteration = [&](const IterationInfo& info) {
    seen.push_back(info);
    return true;
  };
  const Result r = solveChomp(bumpedProblem(), o);
  ASSERT_EQ(r.iterations, 25) << r.message;
  ASSERT_EQ(seen.size(), 25u);
  const auto& total = r.cost_history.at("total");
  const auto& smooth = r.cost_history.at("smoothness");
  for (int k = 0; k < 25; ++k) {
    EXPECT_EQ(seen[k].iteration, k + 1);
    EXPECT_EQ(seen[k].cost, total[k + 1]);
    EXPECT_EQ(seen[k].terms.at("smoothness"), smooth[k + 1]);
    EXPECT_EQ(seen[k].eta, o.eta);
    if (k > 0) {
      EXPECT_LT(seen[k].stationarity, seen[k - 1].stationarity);
    }
  }
  EXPECT_LT(r.stationarity, seen.back().stationarity);  // the final iterate's, measured after it
}

TEST(ChompIterationObserver, ReturningFalseStopsWithoutRestarts) {
  int calls = 0;
  ChompOptions o;
  o.restarts = 3;
  o.on_iteration = [&](const IterationInfo& info) {
    ++calls;
    EXPECT_EQ(info.attempt, 0);
    return info.iteration < 4;
  };
  const Result r = solveChomp(bumpedProblem(), o);
  EXPECT_EQ(r.status, PlanStatus::Stopped);
  EXPECT_EQ(toString(r.status), "stopped");
  EXPECT_EQ(r.iterations, 4);
  EXPECT_EQ(calls, 4);
  EXPECT_TRUE(r.success);  // no obstacles: the stopped iterate is collision-free
  EXPECT_EQ(r.cost_history.at("total").size(), 5u);
}

}  // namespace
}  // namespace legible
