#pragma once
// A penalty on the differences of sigma_0 between neighbouring segments of
// the bull's-eye (Tikhonov regularisation, estimation.smoothing = lambda):
// one residual row per pair of neighbouring LV segments that lie in
// different groups,
//   w (theta_a - theta_b),   w = sqrt(lambda / P) |y| / sigma_ref,
// P the number of such pairs, y the observed values and sigma_ref the
// configured sigma_0. Its cost, 1/2 lambda |y|^2 mean((theta_a -
// theta_b)^2) / sigma_ref^2, is lambda times the observations' own 1/2 |y|^2
// when neighbours differ by sigma_ref on average: lambda = 0.01 lets a
// neighbour differ by 10 % of sigma_ref for a ten-thousandth of it. It
// trades a map's resolution for its stability where the observations leave
// segments nearly undetermined or carry systematic errors (a fitted,
// tracked heart); it biases every estimate towards its neighbours', which
// the posterior's standard deviations do not include. The RV free wall
// (segment 18) has no neighbours here: it is another muscle.
#include <cstddef>
#include <utility>
#include <vector>

namespace heart
{
class SmoothnessPrior
{
public:
  /// groups: the segments of each parameter; lambda >= 0 (0: no rows);
  /// observed: y.
  SmoothnessPrior(const std::vector<std::vector<int>>& groups, double lambda,
                  const std::vector<double>& observed, double sigma_ref_kpa);

  /// The number of rows.
  std::size_t size() const { return _pairs.size(); }
  /// Appends the rows to r and to each column of J (J[j]: parameter j).
  void append(const std::vector<double>& theta, std::vector<double>& r,
              std::vector<std::vector<double>>& J) const;
  /// The rows' Jacobian alone, as columns (J[j]: parameter j).
  std::vector<std::vector<double>> jacobian(std::size_t parameters) const;

private:
  std::vector<std::pair<std::size_t, std::size_t>> _pairs; ///< the groups of each row
  double _weight = 0;                                      ///< w, per kPa
};
} // namespace heart
