// Helpers shared by the observer-room tests: random trajectories and central differences.
#pragma once

#include <functional>
#include <initializer_list>
#include <random>

#include "legible/core/cost.hpp"
#include "legible/core/types.hpp"

namespace legible::testing {

/// A straight line from `a` to `b` in n waypoints plus a smooth random bump on the interior.
inline Trajectory bumpyLine(const Vector& a, const Vector& b, int n, double amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Vector c1(a.size()), c2(a.size());
  for (Eigen::Index j = 0; j < a.size(); ++j) { c1(j) = normal(rng); c2(j) = normal(rng); }
  Trajectory t(n, a.size());
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / (n - 1);
    const double bump = std::sin(M_PI * s);
    const double bump2 = std::sin(2.0 * M_PI * s);
    t.row(i) = ((1 - s) * a + s * b + amplitude * (bump * c1 + 0.5 * bump2 * c2)).transpose();
  }
  return t;
}

/// Central-difference gradient of `f` over rows [first, last] of `x` (other rows left 0).
inline Trajectory centralDifference(const std::function<double(const Trajectory&)>& f, Trajectory x,
                                    int first, int last, double h = 1e-6) {
  Trajectory g = Trajectory::Zero(x.rows(), x.cols());
  for (int i = first; i <= last; ++i)
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      const double keep = x(i, j);
      x(i, j) = keep + h;
      const double fp = f(x);
      x(i, j) = keep - h;
      const double fm = f(x);
      x(i, j) = keep;
      g(i, j) = (fp - fm) / (2 * h);
    }
  return g;
}

/// max |a - b| / max |b| over the rows [first, last].
inline double relativeError(const Trajectory& a, const Trajectory& b, int first, int last) {
  const double scale = b.middleRows(first, last - first + 1).cwiseAbs().maxCoeff();
  return (a - b).middleRows(first, last - first + 1).cwiseAbs().maxCoeff() / std::max(scale, 1e-300);
}

/// Checks a Cost's analytic gradient against central differences on all rows.
inline double costGradientError(Cost& cost, const Trajectory& x, double h = 1e-6) {
  Trajectory g;
  cost.valueAndGradient(x, g);
  const Trajectory fd = centralDifference([&](const Trajectory& y) { return cost.value(y); }, x, 0,
                                          static_cast<int>(x.rows()) - 1, h);
  return relativeError(g, fd, 0, static_cast<int>(x.rows()) - 1);
}

/// A vector from a braced list, for short literal goals and points in tests.
inline Vector vec(std::initializer_list<double> v) {
  Vector x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double a : v) x(i++) = a;
  return x;
}

}  // namespace legible::testing
