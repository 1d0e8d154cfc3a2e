#pragma once
// What the observations say about the estimate, from the residual r and its
// Jacobian J at the optimum (Gauss-Newton's linearisation): the noise
// variance s^2 = |r|^2 / (m - n), the posterior covariance s^2 (J^T J)^-1,
// and the singular values of J diag(theta), the change of the observations
// for a relative change of each parameter: a small one is a direction of
// the parameters that the observations cannot see. A prior's rows add to
// J^T J in the covariance.
#include <vector>

namespace heart
{
struct Posterior
{
  double noise_std;                             ///< s, in the residual's units
  std::vector<double> std;                      ///< per parameter (inf if unidentifiable)
  std::vector<std::vector<double>> correlation; ///< NaN where undefined
  std::vector<double> singular_values;          ///< of J diag(theta), largest first
};

/// J[j] is the column of parameter j. Needs more residuals than parameters.
/// With a prior's rows P (SmoothnessPrior), the covariance is
/// s^2 (J^T J + P^T P)^-1; s, r and J remain the observations' alone, as do
/// the singular values.
Posterior posterior(const std::vector<double>& r, const std::vector<std::vector<double>>& J,
                    const std::vector<double>& theta,
                    const std::vector<std::vector<double>>& prior = {});
} // namespace heart
