#include "legible/observer/laplace_inference.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <vector>

#include "legible/observer/observer.hpp"

namespace legible {
namespace {

using Block = Eigen::MatrixXd;

// The completion's cost C' over the free points z_1 .. z_{m-1} (z_0 = y, z_m = G).
struct Completion {
  const Vector& y;
  const Vector& g;
  const Vector& w;
  const ObserverPotential* u;
  int m, d;
  double dt;

  Vector point(const Vector& z, int j) const {
    if (j == 0) return y;
    if (j == m) return g;
    return z.segment(d * (j - 1), d);
  }
  double cost(const Vector& z) const {
    double c = 0.0;
    for (int j = 0; j < m; ++j) c += 0.5 * ((point(z, j + 1) - point(z, j)).array().square() * w.array()).sum() / dt;
    if (u)
      for (int j = 1; j < m; ++j) c += u->value(point(z, j), nullptr, nullptr) * dt;
    return c;
  }
};

// Block-tridiagonal SPD matrix with diagonal blocks D_j and off-diagonal blocks -B (B = W/dt,
// the same everywhere). Forward Schur complements S_j = D_j - B S_{j-1}^-1 B factor it.
struct BlockTridiagonal {
  std::vector<Block> diag;
  Eigen::VectorXd b;  // the diagonal of B
  std::vector<Eigen::LLT<Block>> s;

  /// The same matrix without its factors: copying a factor that compute() never reached copies
  /// Eigen's uninitialised status field (undefined behaviour that UBSan reports).
  BlockTridiagonal unfactored() const {
    BlockTridiagonal copy;
    copy.diag = diag;
    copy.b = b;
    return copy;
  }

  bool factor() {
    const std::size_t k = diag.size();
    s.resize(k);
    Block prev_inv;
    for (std::size_t j = 0; j < k; ++j) {
      Block sj = diag[j];
      if (j > 0) sj -= b.asDiagonal() * prev_inv * b.asDiagonal();
      s[j].compute(sj);
      if (s[j].info() != Eigen::Success) return false;
      const Block l = s[j].matrixL();
      if ((l.diagonal().array() <= 0.0).any()) return false;
      prev_inv = s[j].solve(Block::Identity(sj.rows(), sj.cols()));
    }
    return true;
  }
  double halfLogDet() const {
    double h = 0.0;
    for (const auto& f : s) {
      const Block l = f.matrixL();
      h += l.diagonal().array().log().sum();
    }
    return h;
  }
  // Solves H x = r (r: k blocks of d rows, any number of columns).
  Block solve(const Block& r) const {
    const int k = static_cast<int>(diag.size()), d = static_cast<int>(b.size());
    Block x = r;
    for (int j = 1; j < k; ++j)
      x.middleRows(d * j, d) += b.asDiagonal() * s[j - 1].solve(x.middleRows(d * (j - 1), d));
    x.middleRows(d * (k - 1), d) = s[k - 1].solve(x.middleRows(d * (k - 1), d));
    for (int j = k - 2; j >= 0; --j)
      x.middleRows(d * j, d) = s[j].solve(x.middleRows(d * j, d) + b.asDiagonal() * x.middleRows(d * (j + 1), d));
    return x;
  }
  // Diagonal blocks of H^-1: (S_j + R_j - D_j)^-1 with R_j the backward Schur complements.
  std::vector<Block> inverseDiagonal() const {
    const int k = static_cast<int>(diag.size());
    std::vector<Block> r(k), out(k);
    r[k - 1] = diag[k - 1];
    for (int j = k - 2; j >= 0; --j)
      r[j] = diag[j] - b.asDiagonal() * r[j + 1].llt().solve(Block(b.asDiagonal())) ;
    for (int j = 0; j < k; ++j) {
      const Block sj = s[j].reconstructedMatrix();
      const Block mj = sj + r[j] - diag[j];
      out[j] = mj.llt().solve(Block::Identity(mj.rows(), mj.cols()));
    }
    return out;
  }
};

}  // namespace

LaplaceInference::LaplaceInference(LaplaceOptions options) : options_(options) {
  if (options_.max_iterations < 1)
    throw InvalidArgument("inference_options max_iterations must be >= 1, got " +
                          std::to_string(options_.max_iterations));
  if (!(options_.tolerance > 0.0) || !std::isfinite(options_.tolerance))
    throw InvalidArgument("inference_options tolerance must be a finite number > 0");
}

std::shared_ptr<const GoalInference> LaplaceInference::clone() const {
  return std::make_shared<LaplaceInference>(options_);
}

std::pair<double, double> LaplaceInference::completion(const Observer& obs, const Vector& y, int goal, int i,
                                                       int n, Vector* gradient) const {
  const int d = obs.observedDim();
  const int m = n - 1 - i;
  const double dt = 1.0 / (n - 1);
  const Vector g = obs.goals().row(goal).transpose();
  const Vector& w = obs.weights();
  const ObserverPotential* u = obs.potential().get();
  if (m <= 1) {
    if (gradient) *gradient = (w.array() * (y - g).array()).matrix() / (m * dt);
    return {0.5 * ((g - y).array().square() * w.array()).sum() / (m * dt), 0.0};
  }
  const Completion c{y, g, w, u, m, d, dt};
  const int nf = (m - 1) * d;
  Vector z(nf);
  for (int j = 1; j < m; ++j) z.segment(d * (j - 1), d) = y + (g - y) * (double(j) / m);
  BlockTridiagonal h;
  h.b = w / dt;
  h.diag.assign(m - 1, Block());
  Vector grad(nf), gu(d);
  Block hu(d, d);
  double f = c.cost(z);
  bool converged = false, polished = false;
  double lambda = 0.0;
  for (int it = 0; it < options_.max_iterations; ++it) {
    for (int j = 1; j < m; ++j) {
      const int r = d * (j - 1);
      grad.segment(r, d) = (w.array() * (2 * c.point(z, j) - c.point(z, j - 1) - c.point(z, j + 1)).array()).matrix() / dt;
      Block dj = Block((2.0 * w / dt).asDiagonal());
      if (u) {
        u->value(c.point(z, j), &gu, &hu);
        grad.segment(r, d) += gu * dt;
        dj += hu * dt;
      }
      h.diag[j - 1] = dj;
    }
    if (!h.factor()) {
      // Away from the optimum the Hessian may be indefinite (on a bump's crest): take a damped
      // step there (Levenberg), but the Laplace approximation needs H > 0 at the optimum.
      // The smallest shift that makes H positive definite, to a factor 2, starting from a
      // quarter of the last one (Levenberg-Marquardt).
      lambda = std::max(0.25 * lambda, 1e-8 * w.maxCoeff() / dt);
      BlockTridiagonal damped = h.unfactored();
      bool ok = false;
      for (int k = 0; k < 80 && !ok; ++k) {
        if (k > 0) lambda *= 2.0;
        damped.diag = h.diag;
        for (Block& b : damped.diag) b.diagonal().array() += lambda;
        ok = damped.factor();
      }
      if (!ok) break;
      const Vector step = damped.solve(grad);
      double s = 1.0, fn = c.cost(z - step);
      while (!(fn < f) && s > 1e-10) { s *= 0.5; fn = c.cost(z - s * step); }
      if (!(fn < f)) break;
      z -= s * step;
      f = fn;
      continue;
    }
    const Vector step = h.solve(grad);
    const double decrement = 0.5 * grad.dot(step);
    if (polished) { converged = true; break; }
    if (decrement <= options_.tolerance * (1.0 + std::abs(f))) {
      // Converged: one more full Newton step (quadratic convergence takes the residual to
      // rounding) so that the envelope theorem holds to rounding, then H at that point.
      z -= step;
      f = c.cost(z);
      polished = true;
      continue;
    }
    double s = 1.0, fn = c.cost(z - step);
    while (fn > f && s > 1e-10) { s *= 0.5; fn = c.cost(z - s * step); }
    z -= s * step;
    f = fn;
  }
  if (!converged) {
    if (!h.factor())
      throw PlanningError("laplace inference: the completion's Hessian is not positive definite where Newton's "
                          "method stopped (the observer's potential is too sharp for the Laplace approximation, Eq. 3.16; "
                          "lower obstacle_weight or widen the obstacles)");
    throw PlanningError("laplace inference: the optimal completion did not converge in " +
                        std::to_string(options_.max_iterations) + " Newton iterations (raise inference_options "
                        "max_iterations)");
  }
  const double half_logdet = h.halfLogDet();
  if (gradient) {
    // Envelope theorem on V', implicit differentiation for 1/2 log|H| (see the header).
    *gradient = (w.array() * (y - c.point(z, 1)).array()).matrix() / dt;
    if (u) {
      Block rhs = Block::Zero(nf, d);
      rhs.topRows(d) = Block(h.b.asDiagonal());
      const Block dz = h.solve(rhs);
      const std::vector<Block> hinv = h.inverseDiagonal();
      for (int col = 0; col < d; ++col) {
        double acc = 0.0;
        for (int j = 1; j < m; ++j) {
          const Vector v = dz.block(d * (j - 1), col, d, 1);
          acc += (hinv[j - 1].cwiseProduct(u->hessianDerivative(c.point(z, j), v))).sum();
        }
        (*gradient)(col) += 0.5 * dt * acc;
      }
    }
  }
  return {f, half_logdet};
}

void LaplaceInference::infer(const Observer& obs, ObserverWorkspace& ws, bool with_gradient) const {
  const int n = static_cast<int>(ws.y.rows());
  const int k = obs.numGoals();
  const int d = obs.observedDim();
  if (with_gradient) {
    ws.score_gradient.setZero(n, k * d);
    ws.start_gradient.setZero(k, d);
  }
  Vector a(k), grad(d);
  for (int g = 0; g < k; ++g) {
    const auto [v, ld] = completion(obs, ws.y.row(0).transpose(), g, 0, n, with_gradient ? &grad : nullptr);
    a(g) = obs.logPrior()(g) + v + ld;
    if (with_gradient) ws.start_gradient.row(g) = grad.transpose();
  }
  for (int i = 1; i < n - 1; ++i) {
    if (ws.source[i] != i) { ws.log_p.row(i).setZero(); continue; }
    for (int g = 0; g < k; ++g) {
      const auto [v, ld] = completion(obs, ws.y.row(i).transpose(), g, i, n, with_gradient ? &grad : nullptr);
      ws.log_p(i, g) = a(g) - v - ld;
      if (with_gradient) ws.score_gradient.block(i, g * d, 1, d) = -grad.transpose();
    }
  }
  normalizeBelief(obs, a, ws);
}

void LaplaceInference::backpropagate(const Observer& obs, ObserverWorkspace& ws) const {
  const int n = static_cast<int>(ws.y.rows());
  const int k = obs.numGoals();
  const int d = obs.observedDim();
  for (int i = 1; i < n - 1; ++i) {
    if (ws.source[i] != i) continue;
    for (int g = 0; g < k; ++g) {
      const double c = ws.ds(i, g);
      if (c == 0.0) continue;
      ws.dy.row(i) += c * ws.score_gradient.block(i, g * d, 1, d);
      ws.dy.row(0) += c * ws.start_gradient.row(g);
    }
  }
}

}  // namespace legible
