#include "legible/norms/finite_difference.hpp"

#include <algorithm>
#include <string>

namespace legible {
namespace {

double binomial(int n, int k) {
  double r = 1.0;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

}  // namespace

FiniteDifference FiniteDifference::restingEnds(int order, int n_points, double scale) {
  if (order < 1) throw InvalidArgument("order must be >= 1, got " + std::to_string(order));
  if (n_points < 2)
    throw InvalidArgument("n_points must be >= 2, got " + std::to_string(n_points));
  FiniteDifference d;
  d.order = order;
  d.n_points = n_points;
  const int ghosts = order - 1;
  const int rows = n_points + order - 2;
  d.first.resize(rows);
  d.coef = RowMatrix::Zero(rows, order + 1);
  for (int r = 0; r < rows; ++r) {
    // Window of order + 1 consecutive points of the ghost-extended sequence, clamped to the
    // real waypoints.
    const int first = std::clamp(r - ghosts, 0, n_points - 1);
    d.first[r] = first;
    for (int j = 0; j <= order; ++j) {
      const int real = std::clamp(r + j - ghosts, 0, n_points - 1);
      const double sign = ((order - j) % 2 == 0) ? 1.0 : -1.0;
      d.coef(r, real - first) += scale * sign * binomial(order, j);
    }
  }
  return d;
}

}  // namespace legible
