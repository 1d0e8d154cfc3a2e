#include "assimilation/posterior.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <petscsys.h>
#include <petscblaslapack.h>
#include <stdexcept>

namespace heart
{
namespace
{
/// Eigenvalues (ascending) and eigenvectors (columns, column-major) of a
/// symmetric n x n matrix.
std::pair<std::vector<double>, std::vector<double>> eigen(std::vector<double> a, int n)
{
  std::vector<double> w(n);
  PetscBLASInt N = n, lwork = std::max(1, 3 * n), info;
  std::vector<double> work(lwork);
  LAPACKsyev_("V", "U", &N, a.data(), &N, w.data(), work.data(), &lwork, &info);
  if (info != 0)
    throw std::runtime_error("the eigenvalues of J^T J did not converge");
  return {w, a};
}

/// (A D)^T (A D) for the columns A[j], D = diag(d), column-major.
std::vector<double> normal_matrix(const std::vector<std::vector<double>>& A, const std::vector<double>& d)
{
  const std::size_t n = A.size();
  std::vector<double> G(n * n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
    {
      double s = 0;
      for (std::size_t k = 0; k < A[i].size(); ++k)
        s += A[i][k] * A[j][k];
      G[i + n * j] = s * d[i] * d[j];
    }
  return G;
}
} // namespace

Posterior posterior(const std::vector<double>& r, const std::vector<std::vector<double>>& J,
                    const std::vector<double>& theta, const std::vector<std::vector<double>>& prior)
{
  const std::size_t n = J.size(), m = r.size();
  if (m <= n)
    throw std::invalid_argument("a posterior needs more observations than parameters");
  double rr = 0;
  for (double x : r)
    rr += x * x;
  Posterior p;
  const double s2 = rr / double(m - n);
  p.noise_std = std::sqrt(s2);

  std::vector<double> G = normal_matrix(J, std::vector<double>(n, 1.0));
  if (!prior.empty())
  {
    const std::vector<double> H = normal_matrix(prior, std::vector<double>(n, 1.0));
    for (std::size_t k = 0; k < G.size(); ++k)
      G[k] += H[k];
  }
  const auto [lambda, V] = eigen(G, int(n));
  // (J^T J)^-1 = V diag(1/lambda) V^T; directions with lambda at round-off
  // level carry no information.
  const double floor = 1e-13 * lambda.back();
  std::vector<std::vector<double>> C(n, std::vector<double>(n, 0.0));
  std::vector<bool> unseen(n, false); // a parameter with a share in such a direction
  for (std::size_t k = 0; k < n; ++k)
  {
    if (!(lambda[k] > floor))
    {
      for (std::size_t i = 0; i < n; ++i)
        unseen[i] = unseen[i] or std::abs(V[i + n * k]) > 1e-3;
      continue;
    }
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        C[i][j] += s2 * V[i + n * k] * V[j + n * k] / lambda[k];
  }
  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  for (std::size_t i = 0; i < n; ++i)
    p.std.push_back(unseen[i] ? inf : std::sqrt(C[i][i]));
  p.correlation.assign(n, std::vector<double>(n, nan));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      if (!unseen[i] and !unseen[j])
        p.correlation[i][j] = C[i][j] / std::sqrt(C[i][i] * C[j][j]);

  const auto [mu, unused] = eigen(normal_matrix(J, theta), int(n));
  for (auto it = mu.rbegin(); it != mu.rend(); ++it)
    p.singular_values.push_back(std::sqrt(std::max(*it, 0.0)));
  return p;
}
} // namespace heart
