#pragma once
// Bounded Gauss-Newton on a least-squares problem, min 1/2 |r(theta)|^2 with
// lower <= theta <= upper, by PETSc TAO's BRGN (no regularisation, Armijo
// steps that start from the full Gauss-Newton step, conjugate gradients on
// J^T J). The residual and its Jacobian come from one callback, evaluated
// once per point. Stops when |theta_n+1 - theta_n| <= tolerance |theta_n|.
//
// Every rank runs its own copy of the optimiser on the same numbers (the
// callback returns the same r and J on every rank, and is collective), so
// the parameters need no distribution.
#include <functional>
#include <string>
#include <vector>

namespace heart
{
struct GaussNewtonSettings
{
  double lower, upper, tolerance;
  int max_iterations;
};

struct GaussNewtonIteration
{
  std::vector<double> theta;
  double cost;          ///< 1/2 |r|^2
  double gradient_norm; ///< of the cost, projected on the bounds
  double relative_step; ///< |theta_n - theta_n-1| / |theta_n-1|, what the tolerance bounds (0 at the start)
  double wall_time_s;   ///< since the start
};

class GaussNewton
{
public:
  /// r(theta) and J = dr/dtheta, J[j] the column of parameter j.
  using Residual = std::function<void(const std::vector<double>& theta, std::vector<double>& r,
                                      std::vector<std::vector<double>>& J)>;
  /// After each iteration (and at the start, iteration 0).
  using Monitor = std::function<void(int iteration, const GaussNewtonIteration&)>;

  GaussNewton(const GaussNewtonSettings& settings, std::size_t residuals, Residual residual,
              Monitor monitor);

  struct Result
  {
    std::vector<double> theta;
    bool converged;
    std::string reason;
    int iterations;
  };
  Result solve(const std::vector<double>& theta0);

private:
  GaussNewtonSettings _settings;
  std::size_t _residuals;
  Residual _residual;
  Monitor _monitor;
};
} // namespace heart
