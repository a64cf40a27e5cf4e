// RaySet: the quasi-Monte Carlo rays of the pointing ray model (thesis Eq. 8.4, Fig. 8.13).
//
// R_G(P) = int delta(P, r, G) w(r) dr / int w(r) dr integrates over ray directions r in a cone
// about the pointer axis. The directions here are a spherical Fibonacci set on the cone's cap:
// ray i has cos(theta_i) = 1 - (1 - cos(theta_max)) (i + 1/2) / n (equal solid angle per ray)
// and azimuth phi_i = phi_0 + i * golden_angle, with phi_0 drawn from `seed` (std::mt19937_64).
// The set is fixed once built, so R_G is a deterministic function of the pointer pose; each
// ray stands for the same solid angle, so the integral becomes sum_i delta_i w_i / sum_i w_i.
//
// Weights increase with the cosine between ray and pointer axis, in one of two families:
//   cosine power:       w = cos(theta)^k                (k >= 0; k = 0 is a uniform torch)
//   von Mises-Fisher:   w = exp(kappa (cos(theta) - 1)) (kappa >= 0; the vMF density on the
//                                                        sphere, up to its constant)
// Directions are in the cone frame (axis +z); the pointer maps them to the world.
#pragma once

#include <cstdint>
#include <string>

#include "legible/core/types.hpp"

namespace legible {

enum class RayWeightKind { CosinePower, VonMisesFisher };

struct RayWeight {
  RayWeightKind kind = RayWeightKind::CosinePower;
  double concentration = 8.0;  ///< k of cos^k, or kappa of von Mises-Fisher
  double operator()(double cos_theta) const;
};

/// "cos" (cosine power) or "vmf" (von Mises-Fisher); throws InvalidArgument naming `arg`.
RayWeightKind rayWeightKindFromName(const std::string& name, const std::string& arg = "weight");

struct RaySetOptions {
  int n_rays = 256;
  double half_angle = 0.5;  ///< cone half-angle theta_max in radians, in (0, pi]
  RayWeight weight;
  std::uint64_t seed = 0;
};

struct RaySet {
  Eigen::Matrix3Xd directions;  ///< unit directions in the cone frame (axis +z), one per column
  Vector weights;               ///< w_i / sum_j w_j (sums to 1)
};

/// Builds the ray set. Throws InvalidArgument for n_rays < 1 (or > 10^6), a half-angle outside
/// (0, pi], a negative or non-finite concentration.
RaySet makeRaySet(const RaySetOptions& options);

}  // namespace legible
