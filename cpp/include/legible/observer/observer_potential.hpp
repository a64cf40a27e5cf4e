// ObserverPotential: a smooth potential u(y) in the observer's observed space, the U of an
// observer cost C' = C + U (thesis Fig. 6.8: an observer who expects the robot to keep away
// from obstacles). The Observer adds it to its cost over the interior waypoints,
//     C'[xi] = C[xi] + sum_{i=1}^{N-2} u(y_i) dt,
// and the Laplace and soft-value-iteration inferences use it in the completions' cost. The
// Laplace inference needs u's Hessian (the Newton solve and the log-determinant of Eq. 3.16)
// and, for its gradient, the third derivative along a direction (the log-determinant moves
// with the optimal completion). Implementations are immutable and thread-safe.
#pragma once

#include <memory>

#include "legible/core/types.hpp"

namespace legible {

class ObserverPotential {
 public:
  virtual ~ObserverPotential() = default;
  /// Dimension of y.
  virtual int dim() const = 0;
  /// u(y); its gradient and Hessian into the non-null pointers (resized by the callee).
  virtual double value(const Vector& y, Vector* gradient, Eigen::MatrixXd* hessian) const = 0;
  /// d/de Hessian(y + e v) at e = 0 (the third derivative contracted with v).
  virtual Eigen::MatrixXd hessianDerivative(const Vector& y, const Vector& v) const = 0;
};

using ObserverPotentialPtr = std::shared_ptr<const ObserverPotential>;

}  // namespace legible
