#include "colloco/ocp/problem.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace colloco {

Phase::Phase(std::shared_ptr<Dynamics> dyn, std::string phaseName)
    : name(std::move(phaseName)), dynamics(std::move(dyn)) {
  const int n = dynamics->nx(), m = dynamics->nu();
  stateLower = Eigen::VectorXd::Constant(n, -kInf);
  stateUpper = Eigen::VectorXd::Constant(n, kInf);
  controlLower = Eigen::VectorXd::Constant(m, -kInf);
  controlUpper = Eigen::VectorXd::Constant(m, kInf);
  initialLower = finalLower = stateLower;
  initialUpper = finalUpper = stateUpper;
  guessInitial = guessFinal = Eigen::VectorXd::Zero(n);
  guessControl = Eigen::VectorXd::Zero(m);
}

Phase& Phase::fixInitialState(int i, double value) {
  initialLower[i] = initialUpper[i] = value;
  guessInitial[i] = value;
  return *this;
}
Phase& Phase::fixFinalState(int i, double value) {
  finalLower[i] = finalUpper[i] = value;
  guessFinal[i] = value;
  return *this;
}
Phase& Phase::fixInitialState(const Eigen::VectorXd& x0) {
  for (int i = 0; i < x0.size(); ++i) fixInitialState(i, x0[i]);
  return *this;
}
Phase& Phase::fixFinalState(const Eigen::VectorXd& xf) {
  for (int i = 0; i < xf.size(); ++i) fixFinalState(i, xf[i]);
  return *this;
}
Phase& Phase::fixDuration(double T) {
  durationLower = durationUpper = guessDuration = T;
  return *this;
}
Phase& Phase::freeDuration(double lower, double upper, double guess) {
  durationLower = lower;
  durationUpper = upper;
  guessDuration = guess;
  return *this;
}

PhaseLinkage PhaseLinkage::continuity(int from, int to, int nx) {
  PhaseLinkage l;
  l.from = from;
  l.to = to;
  l.name = "continuity";
  for (int i = 0; i < nx; ++i) {
    l.target.push_back(i);
    l.source.push_back(i);
    l.sign.push_back(1.0);
    l.offset.push_back(0.0);
  }
  return l;
}

PhaseLinkage PhaseLinkage::periodic(int from, int to, std::vector<int> perm,
                                    std::vector<double> sign, std::vector<double> offset) {
  PhaseLinkage l;
  l.from = from;
  l.to = to;
  l.name = "periodicity";
  l.source = std::move(perm);
  l.sign = std::move(sign);
  l.offset = std::move(offset);
  for (size_t i = 0; i < l.source.size(); ++i) l.target.push_back(static_cast<int>(i));
  return l;
}

PhaseLinkage& PhaseLinkage::only(const std::vector<int>& states) {
  PhaseLinkage kept = *this;
  kept.target.clear();
  kept.source.clear();
  kept.sign.clear();
  kept.offset.clear();
  for (size_t r = 0; r < target.size(); ++r) {
    bool keep = false;
    for (int s : states) keep = keep || s == target[r];
    if (!keep) continue;
    kept.target.push_back(target[r]);
    kept.source.push_back(source[r]);
    kept.sign.push_back(sign[r]);
    kept.offset.push_back(offset[r]);
  }
  *this = kept;
  return *this;
}

int OptimalControlProblem::addPhase(Phase phase) {
  phases.push_back(std::move(phase));
  return static_cast<int>(phases.size()) - 1;
}

void OptimalControlProblem::linkConsecutivePhases() {
  for (size_t k = 0; k + 1 < phases.size(); ++k)
    linkages.push_back(
        PhaseLinkage::continuity(static_cast<int>(k), static_cast<int>(k + 1), phases[k].nx()));
}

void OptimalControlProblem::setParameters(Eigen::VectorXd lower, Eigen::VectorXd upper,
                                          Eigen::VectorXd guess) {
  parameterLower = std::move(lower);
  parameterUpper = std::move(upper);
  parameterGuess = std::move(guess);
}

namespace {

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument("optimal control problem: " + where + ": " + what);
}

void checkBounds(const std::string& where, const std::string& field, const Eigen::VectorXd& lo,
                 const Eigen::VectorXd& hi, int n) {
  if (lo.size() != n || hi.size() != n) {
    std::ostringstream s;
    s << field << " bounds have dimension " << lo.size() << "/" << hi.size() << ", expected " << n;
    fail(where, s.str());
  }
  for (int i = 0; i < n; ++i) {
    if (std::isnan(lo[i]) || std::isnan(hi[i]) || lo[i] > hi[i]) {
      std::ostringstream s;
      s << field << " bounds of component " << i << " are infeasible or NaN: [" << lo[i] << ", "
        << hi[i] << "]";
      fail(where, s.str());
    }
  }
}

void checkFinite(const std::string& where, const std::string& field, const Eigen::VectorXd& v,
                 int n) {
  if (v.size() != n) fail(where, field + " has the wrong dimension");
  if (!v.allFinite()) fail(where, field + " is not finite");
}

}  // namespace

void OptimalControlProblem::validate() const {
  if (phases.empty()) fail("problem", "no phases");
  const int np = this->np();
  checkBounds("problem", "parameter", parameterLower, parameterUpper, np);
  checkFinite("problem", "parameter guess", parameterGuess, np);
  for (size_t k = 0; k < phases.size(); ++k) {
    const Phase& ph = phases[k];
    const std::string where = "phase " + std::to_string(k) + " (" + ph.name + ")";
    if (!ph.dynamics) fail(where, "no dynamics");
    const int nx = ph.nx(), nu = ph.nu();
    if (ph.dynamics->np() != np)
      fail(where, "dynamics expects " + std::to_string(ph.dynamics->np()) +
                      " parameters, the problem has " + std::to_string(np));
    checkBounds(where, "state", ph.stateLower, ph.stateUpper, nx);
    checkBounds(where, "control", ph.controlLower, ph.controlUpper, nu);
    checkBounds(where, "initial state", ph.initialLower.cwiseMax(ph.stateLower),
                ph.initialUpper.cwiseMin(ph.stateUpper), nx);
    checkBounds(where, "final state", ph.finalLower.cwiseMax(ph.stateLower),
                ph.finalUpper.cwiseMin(ph.stateUpper), nx);
    if (!(ph.durationLower <= ph.durationUpper) || ph.durationLower < 0)
      fail(where, "duration bounds are infeasible");
    if (ph.gridPoints < 2) fail(where, "needs at least 2 grid points");
    checkFinite(where, "initial-state guess", ph.guessInitial, nx);
    checkFinite(where, "final-state guess", ph.guessFinal, nx);
    checkFinite(where, "control guess", ph.guessControl, nu);
    if (!std::isfinite(ph.guessDuration)) fail(where, "duration guess is not finite");
    if (!ph.stateNames.empty() && static_cast<int>(ph.stateNames.size()) != nx)
      fail(where, "stateNames has the wrong length");
    if (!ph.controlNames.empty() && static_cast<int>(ph.controlNames.size()) != nu)
      fail(where, "controlNames has the wrong length");
    for (const auto* list : {&ph.pathConstraints, &ph.initialConstraints, &ph.finalConstraints})
      for (const auto& c : *list) {
        if (!c) fail(where, "null constraint");
        if (c->lower.size() != c->size() || c->upper.size() != c->size())
          fail(where, "constraint '" + c->name() + "' bounds have the wrong dimension");
      }
  }
  const int nphase = static_cast<int>(phases.size());
  for (const auto& l : linkages) {
    if (l.from < 0 || l.from >= nphase || l.to < 0 || l.to >= nphase)
      fail("linkage '" + l.name + "'", "phase index out of range");
    const size_t r = l.target.size();
    if (l.source.size() != r || l.sign.size() != r || l.offset.size() != r)
      fail("linkage '" + l.name + "'", "target/source/sign/offset lengths differ");
    for (size_t i = 0; i < r; ++i)
      if (l.target[i] < 0 || l.target[i] >= phases[l.to].nx() || l.source[i] < 0 ||
          l.source[i] >= phases[l.from].nx())
        fail("linkage '" + l.name + "'", "state index out of range");
  }
}

}  // namespace colloco
