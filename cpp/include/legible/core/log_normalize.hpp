// Log-space normalisation over a discrete set (goals, candidate objects, groundings): the
// step P(G | evidence) = exp(s_G) / sum_g exp(s_g) of Eqs. 3.18 and 8.8, done as
// s_G - logsumexp(s) after subtracting the maximum so that no exp overflows. -inf scores
// (impossible members) get probability 0; a set whose scores are all -inf is an error of the
// caller (nothing to normalise) and throws InvalidArgument naming `arg`.
#pragma once

#include <limits>
#include <string>

#include "legible/core/types.hpp"

namespace legible {

/// log-sum-exp of `scores` (finite or -inf entries; NaN and +inf throw InvalidArgument).
inline double logSumExp(const Eigen::Ref<const Vector>& scores, const std::string& arg = "scores") {
  if (scores.size() == 0) throw InvalidArgument(arg + " must not be empty");
  if (scores.hasNaN() || (scores.array() == std::numeric_limits<double>::infinity()).any())
    throw InvalidArgument(arg + " contains NaN or +inf");
  const double m = scores.maxCoeff();
  if (m == -std::numeric_limits<double>::infinity())
    throw InvalidArgument(arg + " are all -inf: no member has positive probability");
  return m + std::log((scores.array() - m).exp().sum());
}

/// log P(member) = s_member - logsumexp(s): normalised log-probabilities of unnormalised
/// log-scores.
inline Vector logNormalize(const Eigen::Ref<const Vector>& scores, const std::string& arg = "scores") {
  return scores.array() - logSumExp(scores, arg);
}

}  // namespace legible
