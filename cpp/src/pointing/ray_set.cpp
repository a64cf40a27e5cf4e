#include "legible/pointing/ray_set.hpp"

#include <cmath>
#include <random>

namespace legible {

double RayWeight::operator()(double cos_theta) const {
  if (kind == RayWeightKind::CosinePower) return std::pow(std::max(cos_theta, 0.0), concentration);
  return std::exp(concentration * (cos_theta - 1.0));
}

RayWeightKind rayWeightKindFromName(const std::string& name, const std::string& arg) {
  if (name == "cos") return RayWeightKind::CosinePower;
  if (name == "vmf") return RayWeightKind::VonMisesFisher;
  throw InvalidArgument(arg + " must be 'cos' (cos^k) or 'vmf' (von Mises-Fisher), got '" + name + "'");
}

RaySet makeRaySet(const RaySetOptions& o) {
  if (o.n_rays < 1 || o.n_rays > 1000000)
    throw InvalidArgument("n_rays must be in [1, 1000000], got " + std::to_string(o.n_rays));
  if (!(o.half_angle > 0.0 && o.half_angle <= M_PI))
    throw InvalidArgument("cone half_angle must be in (0, pi] radians, got " + std::to_string(o.half_angle));
  if (!std::isfinite(o.weight.concentration) || o.weight.concentration < 0.0)
    throw InvalidArgument("ray weight concentration must be finite and >= 0, got " +
                          std::to_string(o.weight.concentration));
  std::mt19937_64 rng(o.seed);
  const double phi0 = std::uniform_real_distribution<double>(0.0, 2.0 * M_PI)(rng);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  const double span = 1.0 - std::cos(o.half_angle);
  RaySet set;
  set.directions.resize(3, o.n_rays);
  set.weights.resize(o.n_rays);
  for (int i = 0; i < o.n_rays; ++i) {
    const double c = 1.0 - span * (i + 0.5) / o.n_rays;
    const double s = std::sqrt(std::max(0.0, 1.0 - c * c));
    const double phi = phi0 + i * golden;
    set.directions.col(i) << s * std::cos(phi), s * std::sin(phi), c;
    set.weights(i) = o.weight(c);
  }
  const double total = set.weights.sum();
  if (!(total > 0.0))
    throw InvalidArgument("ray weights sum to zero: widen the cone or lower the concentration");
  set.weights /= total;
  return set;
}

}  // namespace legible
