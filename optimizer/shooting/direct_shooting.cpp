#include "colloco/shooting/direct_shooting.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace colloco {

namespace {
struct StateRow {
  int node, state;
};
struct PointRows {
  PointConstraint* c;
  int node, row0;
};
}  // namespace

struct DirectShooting::Impl {
  OptimalControlProblem& prob;
  Phase& ph;
  ShootingOptions opt;
  int nx, nu, np, M, uOff, tIdx, x0Off, pOff, nFull, n = 0, m = 0;
  Eigen::VectorXd lbFull, ubFull, guessFull, z, zPert;
  std::vector<int> fullToReduced, reducedToFull;
  std::vector<double> gl, gu;
  std::vector<StateRow> stateRows;
  std::vector<PointRows> pointRows;
  Rk45 rk;
  Rk45::Rhs rhs;
  // integration workspace
  Eigen::VectorXd y, u, p, gNom, gTmp, gradRed;
  Eigen::MatrixXd X, jac;  // jac: m x n, column-major
  double fNom = 0;
  int interval = 0;
  double intervalStart = 0, intervalLength = 1;
  const Eigen::VectorXd* zCur = nullptr;
  bool valuesOk = false, haveValues = false, haveJac = false, jacOk = false;
  long integrations = 0;

  Impl(OptimalControlProblem& problem, const ShootingOptions& o)
      : prob(problem), ph(problem.phases.at(0)), opt(o), rk(o.integrator) {}

  double uAt(int j, int i, const Eigen::VectorXd& zz) const { return zz[uOff + j * nu + i]; }
  bool simulate(const Eigen::VectorXd& zz, double& f, Eigen::VectorXd& g);
};

bool DirectShooting::Impl::simulate(const Eigen::VectorXd& zz, double& f, Eigen::VectorXd& g) {
  ++integrations;
  zCur = &zz;
  const double T = zz[tIdx];
  p = zz.segment(pOff, np);
  y.head(nx) = zz.segment(x0Off, nx);
  y[nx] = 0.0;
  X.col(0) = y.head(nx);
  bool ok = true;
  for (int j = 0; j + 1 < M && ok; ++j) {
    interval = j;
    intervalStart = T * j / (M - 1);
    intervalLength = T / (M - 1);
    ok = rk.integrate(rhs, intervalStart, intervalStart + intervalLength, y);
    X.col(j + 1) = y.head(nx);
  }
  if (!ok) return false;
  f = y[nx];
  for (auto& c : ph.mayerCosts) f += c->eval(T, X.col(M - 1), p);
  int row = 0;
  for (const auto& s : stateRows) g[row++] = X(s.state, s.node);
  for (const auto& pr : pointRows) {
    for (int i = 0; i < nu; ++i) u[i] = uAt(pr.node, i, zz);
    pr.c->eval(T * pr.node / (M - 1), X.col(pr.node), u, p, g.segment(pr.row0, pr.c->size()));
  }
  return std::isfinite(f) && g.allFinite();
}

DirectShooting::DirectShooting(OptimalControlProblem& problem, const ShootingOptions& options)
    : impl_(std::make_unique<Impl>(problem, options)) {
  problem.validate();
  if (problem.phases.size() != 1 || !problem.linkages.empty())
    throw std::invalid_argument("direct shooting: one phase without linkages is supported");
  if (options.controlPoints < 2)
    throw std::invalid_argument("direct shooting: needs >= 2 control points");
  auto& d = *impl_;
  const Phase& ph = d.ph;
  d.nx = ph.nx();
  d.nu = ph.nu();
  d.np = problem.np();
  d.M = options.controlPoints;
  d.uOff = 0;
  d.tIdx = d.M * d.nu;
  d.x0Off = d.tIdx + 1;
  d.pOff = d.x0Off + d.nx;
  d.nFull = d.pOff + d.np;
  d.lbFull.resize(d.nFull);
  d.ubFull.resize(d.nFull);
  d.guessFull.resize(d.nFull);
  for (int j = 0; j < d.M; ++j) {
    d.lbFull.segment(j * d.nu, d.nu) = ph.controlLower;
    d.ubFull.segment(j * d.nu, d.nu) = ph.controlUpper;
    d.guessFull.segment(j * d.nu, d.nu) = ph.guessControl;
  }
  d.lbFull[d.tIdx] = ph.durationLower;
  d.ubFull[d.tIdx] = ph.durationUpper;
  d.guessFull[d.tIdx] = ph.guessDuration;
  d.lbFull.segment(d.x0Off, d.nx) = ph.stateLower.cwiseMax(ph.initialLower);
  d.ubFull.segment(d.x0Off, d.nx) = ph.stateUpper.cwiseMin(ph.initialUpper);
  d.guessFull.segment(d.x0Off, d.nx) = ph.guessInitial;
  d.lbFull.segment(d.pOff, d.np) = problem.parameterLower;
  d.ubFull.segment(d.pOff, d.np) = problem.parameterUpper;
  d.guessFull.segment(d.pOff, d.np) = problem.parameterGuess;
  d.fullToReduced.assign(d.nFull, -1);
  for (int i = 0; i < d.nFull; ++i) {
    if (d.lbFull[i] == d.ubFull[i]) {
      d.guessFull[i] = d.lbFull[i];
      continue;
    }
    d.fullToReduced[i] = static_cast<int>(d.reducedToFull.size());
    d.reducedToFull.push_back(i);
  }
  d.n = static_cast<int>(d.reducedToFull.size());
  // rows: state bounds at nodes 1..M-1, then point constraints
  for (int j = 1; j < d.M; ++j)
    for (int i = 0; i < d.nx; ++i) {
      double lo = ph.stateLower[i], hi = ph.stateUpper[i];
      if (j == d.M - 1) {
        lo = std::max(lo, ph.finalLower[i]);
        hi = std::min(hi, ph.finalUpper[i]);
      }
      if (!std::isfinite(lo) && !std::isfinite(hi)) continue;
      d.stateRows.push_back({j, i});
      d.gl.push_back(lo);
      d.gu.push_back(hi);
    }
  int row = static_cast<int>(d.gl.size());
  auto addPoint = [&](const std::vector<std::shared_ptr<PointConstraint>>& list, int first,
                      int last) {
    for (const auto& c : list)
      for (int j = first; j <= last; ++j) {
        d.pointRows.push_back({c.get(), j, row});
        for (int r = 0; r < c->size(); ++r) {
          d.gl.push_back(c->lower[r]);
          d.gu.push_back(c->upper[r]);
        }
        row += c->size();
      }
  };
  addPoint(ph.pathConstraints, 0, d.M - 1);
  addPoint(ph.initialConstraints, 0, 0);
  addPoint(ph.finalConstraints, d.M - 1, d.M - 1);
  d.m = row;
  // workspace
  d.y.setZero(d.nx + 1);
  d.u.setZero(d.nu);
  d.p.setZero(d.np);
  d.X.setZero(d.nx, d.M);
  d.gNom.setZero(d.m);
  d.gTmp.setZero(d.m);
  d.gradRed.setZero(d.n);
  d.jac.setZero(d.m, d.n);
  d.z = d.guessFull;
  d.zPert = d.z;
  Impl* self = impl_.get();
  d.rhs = [self](double t, const Eigen::VectorXd& yy, Eigen::VectorXd& ydot) {
    Impl& s = *self;
    const double a = std::clamp((t - s.intervalStart) / s.intervalLength, 0.0, 1.0);
    for (int i = 0; i < s.nu; ++i)
      s.u[i] = (1 - a) * s.uAt(s.interval, i, *s.zCur) + a * s.uAt(s.interval + 1, i, *s.zCur);
    s.ph.dynamics->eval(t, yy.head(s.nx), s.u, s.p, ydot.head(s.nx));
    double L = 0;
    for (auto& c : s.ph.lagrangeCosts) L += c->eval(t, yy.head(s.nx), s.u, s.p);
    ydot[s.nx] = L;
  };
}

DirectShooting::~DirectShooting() = default;
int DirectShooting::numVariables() const {
  return impl_->n;
}
int DirectShooting::numConstraints() const {
  return impl_->m;
}
int DirectShooting::jacobianNonZeros() const {
  return impl_->n * impl_->m;
}
long DirectShooting::integrations() const {
  return impl_->integrations;
}

void DirectShooting::bounds(double* xl, double* xu, double* gl, double* gu) const {
  for (int i = 0; i < impl_->n; ++i) {
    xl[i] = impl_->lbFull[impl_->reducedToFull[i]];
    xu[i] = impl_->ubFull[impl_->reducedToFull[i]];
  }
  std::copy(impl_->gl.begin(), impl_->gl.end(), gl);
  std::copy(impl_->gu.begin(), impl_->gu.end(), gu);
}

void DirectShooting::initialPoint(double* x) const {
  for (int i = 0; i < impl_->n; ++i) x[i] = impl_->guessFull[impl_->reducedToFull[i]];
}

bool DirectShooting::objective(const double* x, bool newX, double& f) {
  auto& d = *impl_;
  if (newX || !d.haveValues) {
    for (int i = 0; i < d.n; ++i) d.z[d.reducedToFull[i]] = x[i];
    d.valuesOk = d.simulate(d.z, d.fNom, d.gNom);
    d.haveValues = true;
    d.haveJac = false;
  }
  f = d.fNom;
  return d.valuesOk;
}

bool DirectShooting::constraints(const double* x, bool newX, double* g) {
  double f;
  if (!objective(x, newX, f)) return false;
  std::copy(impl_->gNom.data(), impl_->gNom.data() + impl_->m, g);
  return true;
}

bool DirectShooting::gradient(const double* x, bool newX, double* grad) {
  auto& d = *impl_;
  double f;
  if (!objective(x, newX, f)) return false;
  if (!d.haveJac) {
    // forward differences: one re-integration per free variable
    d.jacOk = true;
    for (int i = 0; i < d.n && d.jacOk; ++i) {
      const int full = d.reducedToFull[i];
      const double step = d.opt.differenceStep * (1.0 + std::abs(d.z[full]));
      d.zPert = d.z;
      d.zPert[full] += step;
      double fp = 0;
      d.jacOk = d.simulate(d.zPert, fp, d.gTmp);
      d.gradRed[i] = (fp - d.fNom) / step;
      d.jac.col(i) = (d.gTmp - d.gNom) / step;
    }
    d.haveJac = true;
  }
  if (grad != d.gradRed.data()) std::copy(d.gradRed.data(), d.gradRed.data() + d.n, grad);
  return d.jacOk;
}

void DirectShooting::jacobianStructure(int* rows, int* cols) const {
  int k = 0;
  for (int c = 0; c < impl_->n; ++c)
    for (int r = 0; r < impl_->m; ++r) {
      rows[k] = r;
      cols[k++] = c;
    }
}

bool DirectShooting::jacobianValues(const double* x, bool newX, double* values) {
  auto& d = *impl_;
  double f;
  if (!objective(x, newX, f)) return false;
  if (!d.haveJac) {
    // gradient() fills the gradient and the Jacobian from the same re-integrations
    if (!gradient(x, false, d.gradRed.data())) return false;
  }
  std::copy(d.jac.data(), d.jac.data() + d.jac.size(), values);
  return d.jacOk;
}

Trajectory DirectShooting::trajectory(const double* x) {
  auto& d = *impl_;
  double f;
  objective(x, true, f);
  Trajectory t;
  TrajectoryPhase tp;
  tp.name = d.ph.name;
  tp.startTime = d.prob.startTime;
  tp.stateNames = d.ph.stateNames;
  tp.controlNames = d.ph.controlNames;
  tp.contacts = d.ph.contacts;
  const double T = d.z[d.tIdx];
  tp.states = d.X;
  tp.controls.resize(d.nu, d.M);
  tp.stateDerivatives.resize(d.nx, d.M);
  for (int j = 0; j < d.M; ++j) {
    tp.times.push_back(tp.startTime + T * j / (d.M - 1));
    for (int i = 0; i < d.nu; ++i) tp.controls(i, j) = d.uAt(j, i, d.z);
    Eigen::VectorXd xj = d.X.col(j), uj = tp.controls.col(j), fj(d.nx);
    d.ph.dynamics->eval(T * j / (d.M - 1), xj, uj, d.p, fj);
    tp.stateDerivatives.col(j) = fj;
  }
  t.phases.push_back(std::move(tp));
  t.parameters = d.z.segment(d.pOff, d.np);
  t.parameterNames = d.prob.parameterNames;
  return t;
}

ShootingResult solveDirectShooting(OptimalControlProblem& problem, const ShootingOptions& options) {
  DirectShooting nlp(problem, options);
  ShootingResult out;
  SolverOptions so = options.solver;
  so.set("hessian_approximation", "limited-memory");
  out.report = solveWithIpopt(nlp, so);
  out.report.sizes.gridPoints = options.controlPoints;
  if (!out.report.x.empty()) out.trajectory = nlp.trajectory(out.report.x.data());
  out.trajectory.converged = out.report.converged;
  out.trajectory.status = out.report.status;
  out.integrations = nlp.integrations();
  return out;
}

}  // namespace colloco
