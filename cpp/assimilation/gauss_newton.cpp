#include "assimilation/gauss_newton.h"

#include <chrono>
#include <cmath>
#include <petsctao.h>
#include <stdexcept>

namespace heart
{
namespace
{
/// What the TAO callbacks share: the last evaluated point and its r, J.
struct Context
{
  GaussNewton::Residual residual;
  GaussNewton::Monitor monitor;
  double tolerance;
  std::vector<double> theta, r;
  std::vector<std::vector<double>> J;
  std::vector<double> previous; ///< the iterate before the current one
  std::chrono::steady_clock::time_point start;
  std::exception_ptr error; ///< thrown by the callback, rethrown after TaoSolve
};

std::vector<double> values(Vec x)
{
  PetscInt n;
  VecGetSize(x, &n);
  const PetscScalar* a;
  VecGetArrayRead(x, &a);
  std::vector<double> v(a, a + n);
  VecRestoreArrayRead(x, &a);
  return v;
}

/// Evaluates r and J at x unless they are already those of x.
PetscErrorCode evaluate(Context& c, Vec x)
{
  const std::vector<double> theta = values(x);
  if (theta == c.theta and !c.r.empty())
    return 0;
  try
  {
    c.residual(theta, c.r, c.J);
    c.theta = theta;
    return 0;
  }
  catch (...)
  {
    c.error = std::current_exception();
    return PETSC_ERR_USER;
  }
}

PetscErrorCode residual(Tao, Vec x, Vec f, void* context)
{
  Context& c = *static_cast<Context*>(context);
  PetscCall(evaluate(c, x));
  PetscScalar* a;
  PetscCall(VecGetArray(f, &a));
  std::copy(c.r.begin(), c.r.end(), a);
  PetscCall(VecRestoreArray(f, &a));
  return 0;
}

PetscErrorCode jacobian(Tao, Vec x, Mat J, Mat, void* context)
{
  Context& c = *static_cast<Context*>(context);
  PetscCall(evaluate(c, x));
  for (PetscInt j = 0; j < PetscInt(c.J.size()); ++j)
    for (PetscInt i = 0; i < PetscInt(c.r.size()); ++i)
      PetscCall(MatSetValue(J, i, j, c.J[j][i], INSERT_VALUES));
  PetscCall(MatAssemblyBegin(J, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(J, MAT_FINAL_ASSEMBLY));
  return 0;
}

/// TAO's own tests (iteration cap, failed line search), then the relative
/// step of the parameters; reports each iteration.
PetscErrorCode converged(Tao tao, void* context)
{
  Context& c = *static_cast<Context*>(context);
  PetscCall(TaoDefaultConvergenceTest(tao, nullptr));
  PetscInt it;
  PetscReal f, gnorm;
  TaoConvergedReason reason;
  PetscCall(TaoGetSolutionStatus(tao, &it, &f, &gnorm, nullptr, nullptr, &reason));
  Vec x;
  PetscCall(TaoGetSolution(tao, &x));
  const std::vector<double> theta = values(x);
  double relative_step = 0;
  if (it > 0)
  {
    double step = 0, size = 0;
    for (std::size_t j = 0; j < theta.size(); ++j)
    {
      step += std::pow(theta[j] - c.previous[j], 2);
      size += std::pow(c.previous[j], 2);
    }
    // From theta = 0 (at a lower bound of 0) any move is an infinite step.
    relative_step = size > 0 ? std::sqrt(step / size) : step > 0 ? INFINITY : 0.0;
    if (reason == TAO_CONTINUE_ITERATING and relative_step <= c.tolerance)
      PetscCall(TaoSetConvergedReason(tao, TAO_CONVERGED_USER));
  }
  c.previous = theta;
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - c.start).count();
  try
  {
    c.monitor(int(it), {theta, f, gnorm, relative_step, t});
  }
  catch (...)
  {
    c.error = std::current_exception();
    return PETSC_ERR_USER;
  }
  return 0;
}
} // namespace

GaussNewton::GaussNewton(const GaussNewtonSettings& settings, std::size_t residuals,
                         Residual residual, Monitor monitor)
    : _settings(settings), _residuals(residuals), _residual(std::move(residual)),
      _monitor(std::move(monitor))
{
}

GaussNewton::Result GaussNewton::solve(const std::vector<double>& theta0)
{
  const PetscInt n = PetscInt(theta0.size()), m = PetscInt(_residuals);
  Context c{_residual, _monitor, _settings.tolerance, {}, {}, {}, {}, std::chrono::steady_clock::now(), nullptr};
  Vec x, lower, upper, r;
  VecCreateSeq(PETSC_COMM_SELF, n, &x);
  for (PetscInt j = 0; j < n; ++j)
    VecSetValue(x, j, theta0[j], INSERT_VALUES);
  VecAssemblyBegin(x);
  VecAssemblyEnd(x);
  VecDuplicate(x, &lower);
  VecDuplicate(x, &upper);
  VecSet(lower, _settings.lower);
  VecSet(upper, _settings.upper);
  VecCreateSeq(PETSC_COMM_SELF, m, &r);
  Mat J;
  MatCreateSeqDense(PETSC_COMM_SELF, m, n, nullptr, &J);

  Tao tao, sub;
  TaoCreate(PETSC_COMM_SELF, &tao);
  TaoSetType(tao, TAOBRGN);
  TaoSetSolution(tao, x);
  TaoSetVariableBounds(tao, lower, upper);
  TaoSetResidualRoutine(tao, r, residual, &c);
  TaoSetJacobianResidualRoutine(tao, J, J, jacobian, &c);
  TaoBRGNSetRegularizerWeight(tao, 0.0); // plain Gauss-Newton
  TaoSetMaximumIterations(tao, _settings.max_iterations);
  TaoSetTolerances(tao, 0.0, 0.0, 0.0); // only the step rule (and the cap) stop it
  // The subsolver does the iterations; set what it uses on it directly.
  TaoBRGNGetSubsolver(tao, &sub);
  TaoLineSearch ls;
  TaoGetLineSearch(sub, &ls);
  TaoLineSearchSetType(ls, TAOLINESEARCHARMIJO);
  KSP ksp;
  TaoGetKSP(sub, &ksp);
  KSPSetType(ksp, KSPCG); // the whole Gauss-Newton step, no trust region
  PC pc;
  KSPGetPC(ksp, &pc);
  PCSetType(pc, PCNONE); // no quasi-Newton memory: an iteration depends on its point only
  TaoSetConvergenceTest(sub, converged, &c);
  // A failing callback stops TaoSolve; its exception, not PETSc's trace, says why.
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  TaoSolve(tao);
  PetscPopErrorHandler();

  TaoConvergedReason reason;
  TaoGetConvergedReason(tao, &reason);
  PetscInt iterations;
  TaoGetIterationNumber(tao, &iterations);
  Result result{values(x), reason > 0, TaoConvergedReasons[reason], int(iterations)};
  TaoDestroy(&tao);
  MatDestroy(&J);
  for (Vec* v : {&x, &lower, &upper, &r})
    VecDestroy(v);
  if (c.error)
    std::rethrow_exception(c.error);
  return result;
}
} // namespace heart
