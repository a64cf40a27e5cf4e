// Goal regions for the observer (thesis Ch. 9 open problem: "continuous goal regions as opposed
// to a set of discrete goal configurations"). A region R is a set of goals in the observer's
// observed space with a uniform density u_R(g); the observer's likelihood of a snippet
// xi_{S->Q} (Q = y reached at time t, tau = 1 - t) given R marginalises the one of a single
// goal (Eq. 3.18 with the quadratic C of observer.hpp, diagonal W):
//
//   P(xi_{S->Q} | R) = exp(-C[xi_{S->Q}]) * E_{g ~ u_R}[ exp(f(g)) ],
//   f(g) = V_g(S, 0) - V_g(y, t) = ||g - S||_W^2 / 2 - ||g - y||_W^2 / (2 tau).
//
// f is a concave quadratic in g for t > 0 (Hessian -W t / tau), so the expectation is a
// Gaussian integral. What a region provides is
//   log M_R(y, S, tau) = log E_{u_R}[exp f]   and the tilted mean  m_R = E[g exp f] / E[exp f],
// because d log M_R / dy = W (m_R - y) / tau and d log M_R / dS = -W (m_R - S): the gradient of
// the point-goal case with the goal replaced by the posterior mean over the region.
//
// Closed form (BoxRegion): g = a + D s, s in the box [lo, hi]^k, with the columns d_j of D
// W-orthogonal (an axis-aligned box: D = I; a segment: k = 1). f separates over s_j:
//   f = f(a) + sum_j (beta_j s_j - kappa_j s_j^2 / 2),  kappa_j = d_j' W d_j (1/tau - 1),
//   beta_j = d_j' W (a - S) + d_j' W (y - a) / tau,
// and each factor is (1/(hi-lo)) int_lo^hi exp(beta s - kappa s^2 / 2) ds, an erf difference
// evaluated with the scaled complementary error function in the tails (no cancellation for
// far-away regions); zero-width axes (lo == hi) are exact point factors, so a box collapsed to
// a point gives the discrete-goal observer back exactly.
// Quadrature (SampledRegion): a weighted set of goals g_k (weights sum to 1),
//   log M = logsumexp_k (log w_k + f(g_k)): Gauss-Legendre nodes of a box (gaussLegendreBox;
// order n per axis is exact for polynomials of degree 2n - 1 per axis), the M-point trapezoidal
// rule on a circle (CircleRegion; exact for trigonometric polynomials of degree < M, and
// geometrically convergent for the analytic integrand), or any sampled set of goal
// configurations (a TSR's samples, IK solutions) with equal weights.
//
// The limit t -> 1 (the last waypoint) is handled by the observer: all mass goes to the regions
// nearest y in ||.||_W (closestPoint). For planning toward a region (region_planning.hpp) each
// region also states membership rows h(y) (equalities = 0, inequalities <= 0) with their
// Jacobian, which a goal-set constraint projects the free last waypoint onto (§4.2.3).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "legible/constraints/constraint.hpp"
#include "legible/core/types.hpp"

namespace legible {

class ObserverRegion {
 public:
  virtual ~ObserverRegion() = default;
  /// "box", "segment", "sampled", "circle".
  virtual std::string kind() const = 0;
  /// Dimension of the space the region lives in (the observer's observed space).
  virtual int dim() const = 0;
  /// Throws InvalidArgument naming `arg` if the region cannot be used with these weights W
  /// (wrong dimension; a BoxRegion whose directions are not W-orthogonal).
  virtual void check(const Vector& weights, const std::string& arg) const;
  /// log M_R(y, S, tau) of the file comment for 0 < tau < 1; the tilted mean into `mean`
  /// (dim entries) when not null. Unchecked (the region observer validates once at
  /// construction); checkedLogMarginal is the entry point for arbitrary input.
  virtual double logMarginal(const Vector& y, const Vector& start, double tau, const Vector& weights,
                             Vector* mean) const = 0;
  /// logMarginal after checking every argument: y, start and weights have dim() finite entries,
  /// 0 < tau < 1, and check(weights, "weights"). Throws InvalidArgument naming the argument.
  double checkedLogMarginal(const Vector& y, const Vector& start, double tau, const Vector& weights,
                            Vector* mean) const;
  /// The point of the region nearest y in ||.||_W.
  virtual Vector closestPoint(const Vector& y, const Vector& weights) const = 0;
  /// A representative point (centre of a box or circle, mean of a sample set).
  virtual Vector centre() const = 0;
  /// Membership rows h(y) with their kinds and Jacobian dh/dy (rows x dim) for goal-set
  /// planning; W is the observer's.
  virtual void membership(const Vector& y, const Vector& weights, Vector& value, std::vector<ConstraintKind>& kind,
                          RowMatrix& jacobian) const = 0;
};

using ObserverRegionPtr = std::shared_ptr<const ObserverRegion>;

/// g = origin + D s, s in [lower, upper] (k entries), closed form (file comment).
class BoxRegion : public ObserverRegion {
 public:
  /// `directions`: dim x k, non-zero columns; lower <= upper. Throws InvalidArgument otherwise.
  BoxRegion(const Vector& origin, const RowMatrix& directions, const Vector& lower, const Vector& upper,
            std::string kind = "box");
  /// The axis-aligned box [lower, upper] (zero-width axes allowed: a point, a face, an edge).
  static std::shared_ptr<BoxRegion> box(const Vector& lower, const Vector& upper);
  /// The segment from a to b (a == b: the point a).
  static std::shared_ptr<BoxRegion> segment(const Vector& a, const Vector& b);

  std::string kind() const override { return kind_; }
  int dim() const override { return static_cast<int>(origin_.size()); }
  void check(const Vector& weights, const std::string& arg) const override;
  double logMarginal(const Vector& y, const Vector& start, double tau, const Vector& weights,
                     Vector* mean) const override;
  Vector closestPoint(const Vector& y, const Vector& weights) const override;
  Vector centre() const override;
  void membership(const Vector& y, const Vector& weights, Vector& value, std::vector<ConstraintKind>& kind,
                  RowMatrix& jacobian) const override;
  const Vector& origin() const { return origin_; }
  const RowMatrix& directions() const { return directions_; }
  const Vector& lower() const { return lower_; }
  const Vector& upper() const { return upper_; }

 private:
  Vector origin_;
  RowMatrix directions_;  // dim x k
  Vector lower_, upper_;
  RowMatrix complement_;  // rows span the Euclidean orthogonal complement of span(D)
  std::string kind_;
};

/// A weighted set of goals (quadrature nodes or samples), log M by logsumexp.
class SampledRegion : public ObserverRegion {
 public:
  /// `points`: one goal per row; `weights`: positive, one per point (normalised to sum 1);
  /// empty = equal weights. Throws InvalidArgument for no points, NaN, bad weights.
  SampledRegion(const RowMatrix& points, const Vector& weights = {}, std::string kind = "sampled");
  std::string kind() const override { return kind_; }
  int dim() const override { return static_cast<int>(points_.cols()); }
  double logMarginal(const Vector& y, const Vector& start, double tau, const Vector& weights,
                     Vector* mean) const override;
  Vector closestPoint(const Vector& y, const Vector& weights) const override;
  Vector centre() const override;
  /// Equality rows y - g_k = 0 for the member g_k nearest y (a finite goal set, §4.2.3).
  void membership(const Vector& y, const Vector& weights, Vector& value, std::vector<ConstraintKind>& kind,
                  RowMatrix& jacobian) const override;
  const RowMatrix& points() const { return points_; }
  const Vector& quadratureWeights() const { return weights_; }

 private:
  RowMatrix points_;
  Vector weights_;
  Vector log_weights_;
  std::string kind_;
};

/// The circle {c + r (cos a u + sin a v)} (u, v orthonormal), integrated by the `nodes`-point
/// trapezoidal rule in a; membership is the exact circle (|y - c| = r in the plane, and the
/// components off the plane zero).
class CircleRegion : public SampledRegion {
 public:
  /// Throws InvalidArgument for r <= 0, u and v not orthonormal (1e-9), nodes < 3, dim < 2.
  CircleRegion(const Vector& centre, const Vector& u, const Vector& v, double radius, int nodes = 64);
  Vector centre() const override { return centre_; }
  void membership(const Vector& y, const Vector& weights, Vector& value, std::vector<ConstraintKind>& kind,
                  RowMatrix& jacobian) const override;
  double radius() const { return radius_; }

 private:
  Vector centre_, u_, v_;
  double radius_;
  RowMatrix complement_;
};

/// Gauss-Legendre nodes and weights on [-1, 1] (n >= 1; weights sum to 2), by Newton's
/// iteration on P_n to machine precision.
void gaussLegendre(int n, Vector& nodes, Vector& weights);
/// The tensor Gauss-Legendre rule of `order` nodes per axis over the box [lower, upper] as a
/// SampledRegion (zero-width axes get one node); at most 200000 nodes in all.
std::shared_ptr<SampledRegion> gaussLegendreBox(const Vector& lower, const Vector& upper, int order);

namespace detail {
/// log (1/(hi-lo)) int_lo^hi exp(beta s - kappa s^2 / 2) ds for kappa > 0 (lo < hi), or
/// beta lo - kappa lo^2 / 2 for lo == hi; the normalised mean of s into `mean`.
double logTruncatedGaussian(double lo, double hi, double beta, double kappa, double* mean);
/// exp(x^2) erfc(x) without overflow.
double erfcx(double x);
}  // namespace detail

}  // namespace legible
