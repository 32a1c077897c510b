#include "colloco/collocation/transcription.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace colloco {

PhaseGrids uniformGrids(const OptimalControlProblem& problem) {
  PhaseGrids grids;
  for (const auto& ph : problem.phases) {
    std::vector<double> g(ph.gridPoints);
    for (int j = 0; j < ph.gridPoints; ++j) g[j] = static_cast<double>(j) / (ph.gridPoints - 1);
    g.back() = 1.0;
    grids.push_back(std::move(g));
  }
  return grids;
}

namespace {

// A dense Jacobian block: its first row and, for every entry in column-major order, the slot in
// the triplet arrays (-1 when the column is a fixed variable).
struct Block {
  int row0 = 0;
  int rows = 0;
  std::vector<int> cols;  // full variable indices
  std::vector<int> slot;  // rows * cols.size()
};

// Coordinates of z = [x; u] (dim s) along which differenceHessian differences, with a mask.
struct Directions {
  std::vector<int> list;
  std::vector<char> mask;
  void set(std::vector<int> l, int s) {
    list = std::move(l);
    mask.assign(s, 0);
    for (int c : list) mask.at(c) = 1;
  }
};

// A constraint evaluated at one point with its Jacobian workspace [Gx Gu (Gt) Gp].
struct ConstraintWork {
  PointConstraint* c = nullptr;
  bool usesT = false;
  Directions hessianDirections;  // c->hessianDifferenceCoordinates(), set with the Hessian
  // Exact: the constraint's Hessian is added to the dynamics' evaluation at its nodes
  // (PointConstraint::linearInOutputsOf the phase's dynamics)
  bool viaDynamics = false;
  Eigen::MatrixXd G;
  Eigen::VectorXd Gt;
  std::vector<Block> blocks;  // one per node it applies to
};

struct PhaseWork {
  int nx = 0, nu = 0, N = 0, offset = 0, stride = 0, tIndex = 0;
  bool timeDependent = false;
  const std::vector<double>* tau = nullptr;
  int defectRow = 0;
  // whether F (nodeValues) and F, Jx, Ju, Jp, Ft (nodeJacobians) hold the current point's grid
  // nodes: kept when only the duration of a time-invariant phase changed (its nodes' states,
  // controls and the parameters are the same), as in the Hessian's duration column
  bool nodeValues = false, nodeJacobians = false;
  // dynamics at nodes and midpoints
  Eigen::MatrixXd F, Fm, Xm, Um, Ft, Ftm;
  std::vector<Eigen::MatrixXd> Jx, Ju, Jp, Jxm, Jum, Jpm;
  Eigen::MatrixXd B, AJ;
  std::vector<Block> defectBlocks;
  std::vector<ConstraintWork> path, initial, final;
  // cost workspace
  Eigen::VectorXd Lx, Lu, Lp, Lxm, Lum, Lpm, a, dx, dp, tmp;
};

struct LinkWork {
  int row0 = 0;
  std::vector<int> toCol, fromCol, toSlot, fromSlot;
};

// Hessian of the Lagrangian by differences of exact first derivatives, per phase. Slots are
// lower-triangle triplet indices of a dense square block, column-major, -1 where the entry is in
// the upper triangle or involves a fixed variable.
struct HessianPhaseWork {
  std::vector<int> nodeSlots;      // N blocks of s x s over [x_j u_j]
  std::vector<int> intervalSlots;  // N-1 blocks of 2s x 2s over [x_j u_j x_j+1 u_j+1]
  Eigen::MatrixXd W;               // nx x N: accumulated multipliers of f at the grid points
  Eigen::VectorXd costW;           // N: weight of the Lagrange-cost Hessian at the grid points
  Eigen::MatrixXd Hn, Hm, Hc, D, HD, Jxs, Jus, Jps;
  Eigen::VectorXd xs, us, fs, g0, g1, gBase, a, mu, Lx, Lu, Lp, dx, dp;
  Directions all, states, dynamics;  // of z = [x; u]: all, the states, the dynamics' own
  // Exact duration column (HessianOption::Exact, see exactDuration): its entries with the
  // phase's node variables (tCol, N s) and with T itself (tt); WT (nx x N) and costWT (N) are
  // the T-derivatives of W and costW; gm (s), e (s), DtE (2 s) midpoint scratch
  bool exactDuration = false;
  std::vector<int> tSlots;  // slot of (T, f) for f = offset .. tIndex (the last: (T, T)), -1 fixed
  Eigen::VectorXd tCol, costWT, gm, e, DtE, dd;
  Eigen::VectorXd nu;  // weights of the dynamics' secondary outputs at a node (viaDynamics)
  Eigen::MatrixXd WT;
  double tt = 0.0;
};

// A Hessian column of the duration or of a parameter: (row, slot) pairs of its lower-triangle
// entries (rows of non-dense variables, and dense rows at or below the diagonal).
struct DenseColumn {
  int index = 0;   // reduced
  int phase = -1;  // the phase whose duration it is, -1 for a parameter
  std::vector<std::pair<int, int>> entries;
};

}  // namespace

struct Transcription::Impl {
  OptimalControlProblem& prob;
  CollocationScheme scheme;
  PhaseGrids grids;
  int np = 0, pOffset = 0, nFull = 0, n = 0, m = 0, nnz = 0;
  Eigen::VectorXd lbFull, ubFull, guessFull, z, gradFull;
  std::vector<int> fullToReduced, reducedToFull;
  std::vector<double> gl, gu;
  std::vector<int> jacRows, jacCols;
  std::vector<PhaseWork> phases;
  std::vector<LinkWork> links;
  bool valuesReady = false, jacobiansReady = false, havePoint = false;
  bool pointPerturbed = false;  // z and the caches hold a perturbed point, not the caller's
  // Hessian (JacobianDifferences and Exact)
  HessianOption hessian = HessianOption::LimitedMemory;
  bool centralDifferences = false;
  std::vector<int> hessRows, hessCols;
  std::vector<HessianPhaseWork> hessPhases;
  std::vector<DenseColumn> denseColumns;
  Eigen::VectorXd xPert, lagA, lagB;
  std::vector<double> jacScratch;
  // starting multipliers (setMultiplierGuess), reduced indices; empty: none
  std::vector<double> guessZL, guessZU, guessLambda;

  Impl(OptimalControlProblem& p, CollocationScheme s, PhaseGrids g, HessianOption hess)
      : prob(p), scheme(s), grids(std::move(g)), hessian(hess) {}

  auto xSeg(const PhaseWork& w, int j) { return z.segment(w.offset + j * w.stride, w.nx); }
  auto uSeg(const PhaseWork& w, int j) { return z.segment(w.offset + j * w.stride + w.nx, w.nu); }
  auto pSeg() { return z.segment(pOffset, np); }
  double T(const PhaseWork& w) const { return z[w.tIndex]; }

  void build();
  Block makeBlock(int row0, int rows, std::vector<int> cols);
  void setPoint(const double* x, bool newX);
  void computeValues();
  void computeJacobians();
  void fillDefectBlock(PhaseWork& w, int j);
  void buildHessian();
};

Block Transcription::Impl::makeBlock(int row0, int rows, std::vector<int> cols) {
  Block b;
  b.row0 = row0;
  b.rows = rows;
  b.cols = std::move(cols);
  b.slot.assign(static_cast<size_t>(rows) * b.cols.size(), -1);
  for (size_t c = 0; c < b.cols.size(); ++c) {
    const int red = fullToReduced[b.cols[c]];
    if (red < 0) continue;
    for (int r = 0; r < rows; ++r) {
      b.slot[c * rows + r] = static_cast<int>(jacRows.size());
      jacRows.push_back(row0 + r);
      jacCols.push_back(red);
    }
  }
  return b;
}

void Transcription::Impl::build() {
  prob.validate();
  if (grids.empty()) grids = uniformGrids(prob);
  if (grids.size() != prob.phases.size())
    throw std::invalid_argument("transcription: one grid per phase is needed");
  for (size_t k = 0; k < grids.size(); ++k) {
    const auto& g = grids[k];
    bool ok = g.size() >= 2 && g.front() == 0.0 && g.back() == 1.0;
    for (size_t j = 1; ok && j < g.size(); ++j) ok = g[j] > g[j - 1];
    if (!ok)
      throw std::invalid_argument("transcription: grid of phase " + std::to_string(k) +
                                  " must increase from 0 to 1 with >= 2 points");
  }
  np = prob.np();

  // variable layout
  int offset = 0;
  phases.resize(prob.phases.size());
  for (size_t k = 0; k < prob.phases.size(); ++k) {
    const Phase& ph = prob.phases[k];
    PhaseWork& w = phases[k];
    w.nx = ph.nx();
    w.nu = ph.nu();
    w.N = static_cast<int>(grids[k].size());
    w.tau = &grids[k];
    w.stride = w.nx + w.nu;
    w.offset = offset;
    w.tIndex = offset + w.N * w.stride;
    w.timeDependent = ph.dynamics->timeDependent();
    offset = w.tIndex + 1;
  }
  pOffset = offset;
  nFull = offset + np;

  // bounds and guess in full space
  lbFull.resize(nFull);
  ubFull.resize(nFull);
  for (size_t k = 0; k < prob.phases.size(); ++k) {
    const Phase& ph = prob.phases[k];
    const PhaseWork& w = phases[k];
    for (int j = 0; j < w.N; ++j) {
      Eigen::VectorXd lo = ph.stateLower, hi = ph.stateUpper;
      if (j == 0) {
        lo = lo.cwiseMax(ph.initialLower);
        hi = hi.cwiseMin(ph.initialUpper);
      }
      if (j == w.N - 1) {
        lo = lo.cwiseMax(ph.finalLower);
        hi = hi.cwiseMin(ph.finalUpper);
      }
      lbFull.segment(w.offset + j * w.stride, w.nx) = lo;
      ubFull.segment(w.offset + j * w.stride, w.nx) = hi;
      lbFull.segment(w.offset + j * w.stride + w.nx, w.nu) = ph.controlLower;
      ubFull.segment(w.offset + j * w.stride + w.nx, w.nu) = ph.controlUpper;
    }
    lbFull[w.tIndex] = ph.durationLower;
    ubFull[w.tIndex] = ph.durationUpper;
  }
  lbFull.segment(pOffset, np) = prob.parameterLower;
  ubFull.segment(pOffset, np) = prob.parameterUpper;

  // fixed variables are removed
  fullToReduced.assign(nFull, -1);
  for (int i = 0; i < nFull; ++i)
    if (lbFull[i] != ubFull[i]) {
      fullToReduced[i] = static_cast<int>(reducedToFull.size());
      reducedToFull.push_back(i);
    }
  n = static_cast<int>(reducedToFull.size());
  z = lbFull;  // fixed values; free ones are overwritten at each point
  gradFull.setZero(nFull);

  // constraint rows and Jacobian blocks
  int row = 0;
  auto addRows = [&](int count, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
    for (int i = 0; i < count; ++i) {
      gl.push_back(lo[i]);
      gu.push_back(hi[i]);
    }
    row += count;
  };
  for (size_t k = 0; k < prob.phases.size(); ++k) {
    Phase& ph = prob.phases[k];
    PhaseWork& w = phases[k];
    const int nx = w.nx, nu = w.nu, N = w.N;
    w.defectRow = row;
    const Eigen::VectorXd zeros = Eigen::VectorXd::Zero(nx);
    for (int j = 0; j + 1 < N; ++j) {
      std::vector<int> cols;
      for (int c = 0; c < 2 * w.stride; ++c) cols.push_back(w.offset + j * w.stride + c);
      cols.push_back(w.tIndex);
      for (int i = 0; i < np; ++i) cols.push_back(pOffset + i);
      w.defectBlocks.push_back(makeBlock(row, nx, std::move(cols)));
      addRows(nx, zeros, zeros);
    }
    auto addConstraints = [&](std::vector<std::shared_ptr<PointConstraint>>& list,
                              std::vector<ConstraintWork>& work, int first, int last,
                              bool atStart) {
      for (auto& c : list) {
        ConstraintWork cw;
        cw.c = c.get();
        cw.usesT = !atStart && c->timeDependent();
        const int ng = c->size();
        cw.G.setZero(ng, w.stride + (cw.usesT ? 1 : 0) + np);
        cw.Gt.setZero(ng);
        for (int j = first; j <= last; ++j) {
          std::vector<int> cols;
          for (int i = 0; i < w.stride; ++i) cols.push_back(w.offset + j * w.stride + i);
          if (cw.usesT) cols.push_back(w.tIndex);
          for (int i = 0; i < np; ++i) cols.push_back(pOffset + i);
          cw.blocks.push_back(makeBlock(row, ng, std::move(cols)));
          addRows(ng, c->lower, c->upper);
        }
        work.push_back(std::move(cw));
      }
    };
    addConstraints(ph.pathConstraints, w.path, 0, N - 1, false);
    addConstraints(ph.initialConstraints, w.initial, 0, 0, true);
    addConstraints(ph.finalConstraints, w.final, N - 1, N - 1, false);

    // workspace
    w.F.setZero(nx, N);
    w.Ft.setZero(nx, N);
    w.Fm.setZero(nx, N - 1);
    w.Ftm.setZero(nx, N - 1);
    w.Xm.setZero(nx, N - 1);
    w.Um.setZero(nu, N - 1);
    w.Jx.assign(N, Eigen::MatrixXd::Zero(nx, nx));
    w.Ju.assign(N, Eigen::MatrixXd::Zero(nx, nu));
    w.Jp.assign(N, Eigen::MatrixXd::Zero(nx, np));
    w.Jxm.assign(N - 1, Eigen::MatrixXd::Zero(nx, nx));
    w.Jum.assign(N - 1, Eigen::MatrixXd::Zero(nx, nu));
    w.Jpm.assign(N - 1, Eigen::MatrixXd::Zero(nx, np));
    w.B.setZero(nx, 2 * w.stride + 1 + np);
    w.AJ.setZero(nx, std::max(nx, std::max(nu, np)));
    for (auto* v : {&w.Lx, &w.Lxm, &w.a, &w.dx, &w.tmp}) v->setZero(nx);
    for (auto* v : {&w.Lu, &w.Lum}) v->setZero(nu);
    for (auto* v : {&w.Lp, &w.Lpm, &w.dp}) v->setZero(np);
  }
  for (const auto& l : prob.linkages) {
    LinkWork lw;
    lw.row0 = row;
    const PhaseWork& from = phases[l.from];
    const PhaseWork& to = phases[l.to];
    for (int r = 0; r < l.size(); ++r) {
      lw.toCol.push_back(to.offset + l.target[r]);
      lw.fromCol.push_back(from.offset + (from.N - 1) * from.stride + l.source[r]);
      auto slotOf = [&](int col) {
        const int red = fullToReduced[col];
        if (red < 0) return -1;
        jacRows.push_back(row + r);
        jacCols.push_back(red);
        return static_cast<int>(jacRows.size()) - 1;
      };
      lw.toSlot.push_back(slotOf(lw.toCol.back()));
      lw.fromSlot.push_back(slotOf(lw.fromCol.back()));
    }
    const Eigen::VectorXd zeros = Eigen::VectorXd::Zero(l.size());
    addRows(l.size(), zeros, zeros);
    links.push_back(std::move(lw));
  }
  m = row;
  nnz = static_cast<int>(jacRows.size());
  if (hessian != HessianOption::LimitedMemory) buildHessian();
}

void Transcription::Impl::buildHessian() {
  // lower-triangle pairs (row >= col, reduced indices; the reduction keeps the order)
  std::vector<std::pair<int, int>> pairs;
  size_t expected = 0;
  for (const PhaseWork& w : phases)
    expected += static_cast<size_t>(w.N) * w.stride * (2 * w.stride + 1) + w.tIndex - w.offset + np;
  pairs.reserve(expected);
  auto add = [&](int fa, int fb) {
    const int ra = fullToReduced[fa], rb = fullToReduced[fb];
    if (ra >= 0 && rb >= 0) pairs.emplace_back(std::max(ra, rb), std::min(ra, rb));
  };
  std::vector<char> dense(n, 0);
  for (const PhaseWork& w : phases) {
    const int s = w.stride;
    for (int j = 0; j + 1 < w.N; ++j)
      for (int b = 0; b < 2 * s; ++b)
        for (int a = b; a < 2 * s; ++a) add(w.offset + j * s + a, w.offset + j * s + b);
    if (fullToReduced[w.tIndex] >= 0) {
      dense[fullToReduced[w.tIndex]] = 1;
      for (int f = w.offset; f <= w.tIndex; ++f) add(f, w.tIndex);
      for (int i = 0; i < np; ++i) add(pOffset + i, w.tIndex);
    }
  }
  for (int i = 0; i < np; ++i) {
    if (fullToReduced[pOffset + i] < 0) continue;
    dense[fullToReduced[pOffset + i]] = 1;
    for (int f = 0; f < nFull; ++f) add(f, pOffset + i);
  }
  // sort by row (buckets), then each row's columns; drop repeats
  std::vector<int> rowStart(n + 1, 0), next, cols(pairs.size());
  for (const auto& pr : pairs) ++rowStart[pr.first + 1];
  for (int r = 0; r < n; ++r) rowStart[r + 1] += rowStart[r];
  next.assign(rowStart.begin(), rowStart.end() - 1);
  for (const auto& [r, c] : pairs) cols[next[r]++] = c;
  hessRows.reserve(pairs.size());
  hessCols.reserve(pairs.size());
  std::vector<int> hessRowStart(n + 1, 0);
  for (int r = 0; r < n; ++r) {
    std::sort(cols.begin() + rowStart[r], cols.begin() + rowStart[r + 1]);
    for (int e = rowStart[r]; e < rowStart[r + 1]; ++e) {
      if (e > rowStart[r] && cols[e] == cols[e - 1]) continue;
      hessRows.push_back(r);
      hessCols.push_back(cols[e]);
    }
    hessRowStart[r + 1] = static_cast<int>(hessRows.size());
  }
  // the slot of lower-triangle entry (ra, rb), ra >= rb, reduced indices
  auto reducedSlot = [&](int ra, int rb) {
    const auto first = hessCols.begin() + hessRowStart[ra];
    return static_cast<int>(std::lower_bound(first, hessCols.begin() + hessRowStart[ra + 1], rb) -
                            hessCols.begin());
  };
  auto slotOf = [&](int fa, int fb) {
    const int ra = fullToReduced[fa], rb = fullToReduced[fb];
    if (ra < 0 || rb < 0 || ra < rb) return -1;
    return reducedSlot(ra, rb);
  };
  hessPhases.resize(phases.size());
  for (size_t k = 0; k < phases.size(); ++k) {
    const PhaseWork& w = phases[k];
    HessianPhaseWork& hw = hessPhases[k];
    const int s = w.stride, nx = w.nx, nu = w.nu;
    hw.nodeSlots.assign(static_cast<size_t>(w.N) * s * s, -1);
    hw.intervalSlots.assign(static_cast<size_t>(w.N - 1) * 4 * s * s, -1);
    for (int j = 0; j < w.N; ++j)
      for (int b = 0; b < s; ++b)
        for (int a = b; a < s; ++a)
          hw.nodeSlots[static_cast<size_t>(j) * s * s + b * s + a] =
              slotOf(w.offset + j * s + a, w.offset + j * s + b);
    for (int j = 0; j + 1 < w.N; ++j)
      for (int b = 0; b < 2 * s; ++b)
        for (int a = b; a < 2 * s; ++a)
          hw.intervalSlots[static_cast<size_t>(j) * 4 * s * s + b * 2 * s + a] =
              slotOf(w.offset + j * s + a, w.offset + j * s + b);
    hw.W.setZero(nx, w.N);
    hw.costW.setZero(w.N);
    for (auto* M : {&hw.Hn, &hw.Hm, &hw.Hc}) M->setZero(s, s);
    hw.D.setZero(s, 2 * s);
    hw.HD.setZero(s, 2 * s);
    hw.Jxs.setZero(nx, nx);
    hw.Jus.setZero(nx, nu);
    hw.Jps.setZero(nx, np);
    for (auto* v : {&hw.fs, &hw.a, &hw.mu, &hw.Lx, &hw.dx}) v->setZero(nx);
    for (auto* v : {&hw.Lu, &hw.us}) v->setZero(nu);
    for (auto* v : {&hw.Lp, &hw.dp}) v->setZero(np);
    hw.xs.setZero(nx);
    hw.g0.setZero(s);
    hw.g1.setZero(s);
    hw.gBase.setZero(s);
    std::vector<int> all(s), states(nx);
    for (int i = 0; i < s; ++i) all[i] = i;
    for (int i = 0; i < nx; ++i) states[i] = i;
    hw.all.set(all, s);
    hw.states.set(states, s);
    hw.dynamics.set(prob.phases[k].dynamics->hessianDifferenceCoordinates(), s);
    const Dynamics& dyn = *prob.phases[k].dynamics;
    const bool outputs = hessian == HessianOption::Exact && dyn.hessianOutputs() > 0;
    for (auto* list : {&phases[k].path, &phases[k].initial, &phases[k].final})
      for (ConstraintWork& cw : *list) {
        cw.hessianDirections.set(cw.c->hessianDifferenceCoordinates(nx, nu), s);
        cw.viaDynamics = outputs && cw.c->linearInOutputsOf(dyn);
      }
    hw.nu.setZero(outputs ? dyn.hessianOutputs() : 0);
    // The duration column in closed form: T enters only through h = T Δτ (time-invariant
    // dynamics, costs and constraints), and no free parameter shares the column's entries
    const Phase& ph = prob.phases[k];
    bool exactT =
        hessian == HessianOption::Exact && fullToReduced[w.tIndex] >= 0 && !w.timeDependent;
    for (int i = 0; i < np && exactT; ++i) exactT = fullToReduced[pOffset + i] < 0;
    for (const auto* list : {&w.path, &w.initial, &w.final})
      for (const ConstraintWork& cw : *list) exactT = exactT && !cw.usesT;
    for (const auto& c : ph.lagrangeCosts) exactT = exactT && c->timeInvariant();
    for (const auto& c : ph.mayerCosts) exactT = exactT && c->hasDurationHessian();
    hw.exactDuration = exactT;
    hw.tSlots.assign(w.tIndex - w.offset + 1, -1);
    for (int f = w.offset; f <= w.tIndex; ++f) hw.tSlots[f - w.offset] = slotOf(w.tIndex, f);
    hw.tCol.setZero(static_cast<Eigen::Index>(w.N) * s);
    hw.costWT.setZero(w.N);
    hw.WT.setZero(nx, w.N);
    hw.gm.setZero(s);
    hw.e.setZero(s);
    hw.DtE.setZero(2 * s);
    hw.dd.setZero(nx);
  }
  // dense columns: durations and parameters, from differences of the Lagrangian gradient
  std::vector<std::vector<int>> coupled(n);  // rows coupled to each dense column
  for (size_t i = 0; i < hessRows.size(); ++i) {
    const int r = hessRows[i], c = hessCols[i];
    if (dense[c]) coupled[c].push_back(r);
    if (dense[r] && r != c) coupled[r].push_back(c);
  }
  for (int d = 0; d < n; ++d) {
    if (!dense[d]) continue;
    DenseColumn col;
    col.index = d;
    for (size_t k = 0; k < phases.size(); ++k)
      if (fullToReduced[phases[k].tIndex] == d) col.phase = static_cast<int>(k);
    for (int r : coupled[d]) {
      if (dense[r] && r < d) continue;  // taken from column r
      col.entries.emplace_back(r, reducedSlot(std::max(r, d), std::min(r, d)));
    }
    denseColumns.push_back(std::move(col));
  }
  xPert.setZero(n);
  lagA.setZero(n);
  lagB.setZero(n);
  jacScratch.assign(nnz, 0.0);
}

void Transcription::Impl::setPoint(const double* x, bool newX) {
  if (!newX && havePoint && !pointPerturbed) return;
  pointPerturbed = false;
  // which phases' grid-node evaluations stay valid: all of the phase's node variables and the
  // parameters unchanged, and the phase time-invariant or its duration unchanged
  bool paramsSame = havePoint;
  for (int i = 0; i < n && paramsSame; ++i) {
    const int f = reducedToFull[i];
    if (f >= pOffset) paramsSame = z[f] == x[i];
  }
  for (PhaseWork& w : phases) {
    bool same = paramsSame;
    for (int i = 0; i < n && same; ++i) {
      const int f = reducedToFull[i];
      if (f >= w.offset && f < w.tIndex) same = z[f] == x[i];
      if (f == w.tIndex && w.timeDependent) same = z[f] == x[i];
    }
    if (!same) w.nodeValues = w.nodeJacobians = false;
  }
  for (int i = 0; i < n; ++i) z[reducedToFull[i]] = x[i];
  havePoint = true;
  valuesReady = jacobiansReady = false;
}

void Transcription::Impl::computeValues() {
  if (valuesReady) return;
  for (size_t k = 0; k < phases.size(); ++k) {
    PhaseWork& w = phases[k];
    Dynamics& dyn = *prob.phases[k].dynamics;
    const double Tk = T(w);
    const auto& tau = *w.tau;
    if (!w.nodeValues && !w.nodeJacobians)
      for (int j = 0; j < w.N; ++j)
        dyn.eval(Tk * tau[j], xSeg(w, j), uSeg(w, j), pSeg(), w.F.col(j));
    w.nodeValues = true;
    if (scheme != CollocationScheme::HermiteSimpson) continue;
    for (int j = 0; j + 1 < w.N; ++j) {
      const double h = Tk * (tau[j + 1] - tau[j]);
      w.Xm.col(j) = 0.5 * (xSeg(w, j) + xSeg(w, j + 1)) + (h / 8) * (w.F.col(j) - w.F.col(j + 1));
      w.Um.col(j) = 0.5 * (uSeg(w, j) + uSeg(w, j + 1));
      dyn.eval(Tk * 0.5 * (tau[j] + tau[j + 1]), w.Xm.col(j), w.Um.col(j), pSeg(), w.Fm.col(j));
    }
  }
  valuesReady = true;
}

void Transcription::Impl::computeJacobians() {
  if (jacobiansReady) return;
  for (size_t k = 0; k < phases.size(); ++k) {
    PhaseWork& w = phases[k];
    Dynamics& dyn = *prob.phases[k].dynamics;
    const double Tk = T(w);
    const auto& tau = *w.tau;
    for (int j = 0; j < w.N && !w.nodeJacobians; ++j) {
      dyn.jacobian(Tk * tau[j], xSeg(w, j), uSeg(w, j), pSeg(), w.F.col(j), w.Jx[j], w.Ju[j],
                   w.Jp[j]);
      if (w.timeDependent)
        dyn.timeDerivative(Tk * tau[j], xSeg(w, j), uSeg(w, j), pSeg(), w.Ft.col(j));
    }
    w.nodeValues = w.nodeJacobians = true;
    if (scheme != CollocationScheme::HermiteSimpson) continue;
    for (int j = 0; j + 1 < w.N; ++j) {
      const double h = Tk * (tau[j + 1] - tau[j]);
      const double tm = Tk * 0.5 * (tau[j] + tau[j + 1]);
      w.Xm.col(j) = 0.5 * (xSeg(w, j) + xSeg(w, j + 1)) + (h / 8) * (w.F.col(j) - w.F.col(j + 1));
      w.Um.col(j) = 0.5 * (uSeg(w, j) + uSeg(w, j + 1));
      dyn.jacobian(tm, w.Xm.col(j), w.Um.col(j), pSeg(), w.Fm.col(j), w.Jxm[j], w.Jum[j], w.Jpm[j]);
      if (w.timeDependent) dyn.timeDerivative(tm, w.Xm.col(j), w.Um.col(j), pSeg(), w.Ftm.col(j));
    }
  }
  valuesReady = jacobiansReady = true;
}

// B = d(defect_j)/d[x_j u_j x_{j+1} u_{j+1} T p]
namespace {

// out = A B for small dense blocks whose B has many exact zeros (the Jacobians of dynamics:
// identity blocks q̇ = v, diagonal activation dynamics): column by column, skipping B's zeros.
// A, B, out: column-major matrices or blocks of them (contiguous columns).
template <class MA, class MB, class MO>
void productSkippingZeros(const MA& A, const MB& B, MO&& out) {
  const Eigen::Index rows = A.rows(), inner = A.cols();
  for (Eigen::Index c = 0; c < B.cols(); ++c) {
    double* o = out.col(c).data();
    const double* b = B.col(c).data();
    std::fill(o, o + rows, 0.0);
    for (Eigen::Index i = 0; i < inner; ++i) {
      const double bi = b[i];
      if (bi == 0.0) continue;
      const double* a = A.col(i).data();
      for (Eigen::Index r = 0; r < rows; ++r) o[r] += a[r] * bi;
    }
  }
}

}  // namespace

void Transcription::Impl::fillDefectBlock(PhaseWork& w, int j) {
  const int nx = w.nx, nu = w.nu, s = w.stride, np_ = np;
  const auto& tau = *w.tau;
  const double dtau = tau[j + 1] - tau[j], h = T(w) * dtau;
  auto& B = w.B;
  auto Bx0 = B.block(0, 0, nx, nx);
  auto Bu0 = B.block(0, nx, nx, nu);
  auto Bx1 = B.block(0, s, nx, nx);
  auto Bu1 = B.block(0, s + nx, nx, nu);
  auto BT = B.col(2 * s);
  auto Bp = B.block(0, 2 * s + 1, nx, np_);
  if (scheme == CollocationScheme::Trapezoidal) {
    Bx0 = -(h / 2) * w.Jx[j];
    Bx0.diagonal().array() -= 1.0;
    Bu0 = -(h / 2) * w.Ju[j];
    Bx1 = -(h / 2) * w.Jx[j + 1];
    Bx1.diagonal().array() += 1.0;
    Bu1 = -(h / 2) * w.Ju[j + 1];
    Bp = -(h / 2) * (w.Jp[j] + w.Jp[j + 1]);
    BT = -(dtau / 2) * (w.F.col(j) + w.F.col(j + 1));
    if (w.timeDependent) BT -= (h / 2) * (tau[j] * w.Ft.col(j) + tau[j + 1] * w.Ft.col(j + 1));
    return;
  }
  const auto& A = w.Jxm[j];
  const double c1 = h / 6, c2 = h / 3, c3 = h * h / 12;
  auto AJx = w.AJ.leftCols(nx);
  productSkippingZeros(A, w.Jx[j], AJx);
  Bx0 = -c1 * w.Jx[j] - c2 * A - c3 * AJx;
  Bx0.diagonal().array() -= 1.0;
  productSkippingZeros(A, w.Jx[j + 1], AJx);
  Bx1 = -c1 * w.Jx[j + 1] - c2 * A + c3 * AJx;
  Bx1.diagonal().array() += 1.0;
  auto AJu = w.AJ.leftCols(nu);
  productSkippingZeros(A, w.Ju[j], AJu);
  Bu0 = -c1 * w.Ju[j] - c3 * AJu - c2 * w.Jum[j];
  productSkippingZeros(A, w.Ju[j + 1], AJu);
  Bu1 = -c1 * w.Ju[j + 1] + c3 * AJu - c2 * w.Jum[j];
  if (np_ > 0) {
    auto AJp = w.AJ.leftCols(np_);
    AJp.noalias() = A * (w.Jp[j] - w.Jp[j + 1]);
    Bp = -c1 * (w.Jp[j] + w.Jp[j + 1]) - (2 * h / 3) * w.Jpm[j] - c3 * AJp;
  }
  w.tmp = w.F.col(j) - w.F.col(j + 1);
  BT.noalias() = -(h * dtau / 12) * (A * w.tmp);
  BT -= (dtau / 6) * (w.F.col(j) + 4 * w.Fm.col(j) + w.F.col(j + 1));
  if (w.timeDependent) {
    const double tm = 0.5 * (tau[j] + tau[j + 1]);
    w.tmp = tau[j] * w.Ft.col(j) - tau[j + 1] * w.Ft.col(j + 1);
    BT.noalias() -= (h * h / 12) * (A * w.tmp);
    BT -= c1 * (tau[j] * w.Ft.col(j) + tau[j + 1] * w.Ft.col(j + 1) + 4 * tm * w.Ftm.col(j));
  }
}

Transcription::Transcription(OptimalControlProblem& problem, CollocationScheme scheme,
                             PhaseGrids grids, HessianOption hessian)
    : impl_(std::make_unique<Impl>(problem, scheme, std::move(grids), hessian)) {
  if (hessian == HessianOption::Exact)
    for (size_t k = 0; k < problem.phases.size(); ++k) {
      const auto& dyn = problem.phases[k].dynamics;
      if (dyn && !dyn->hasWeightedHessian())
        throw std::invalid_argument("phase " + std::to_string(k) + " (" + problem.phases[k].name +
                                    "): the exact Hessian needs second derivatives of the "
                                    "dynamics, which this phase's dynamics do not provide");
    }
  impl_->build();
  setGuessFromProblem();
}

Transcription::~Transcription() = default;

int Transcription::numVariables() const {
  return impl_->n;
}
int Transcription::numConstraints() const {
  return impl_->m;
}
int Transcription::jacobianNonZeros() const {
  return impl_->nnz;
}
const PhaseGrids& Transcription::grids() const {
  return impl_->grids;
}
CollocationScheme Transcription::scheme() const {
  return impl_->scheme;
}

int Transcription::stateIndex(int k, int j, int i) const {
  const auto& w = impl_->phases.at(k);
  return w.offset + j * w.stride + i;
}
int Transcription::controlIndex(int k, int j, int i) const {
  const auto& w = impl_->phases.at(k);
  return w.offset + j * w.stride + w.nx + i;
}
int Transcription::durationIndex(int k) const {
  return impl_->phases.at(k).tIndex;
}
int Transcription::reducedIndex(int full) const {
  return impl_->fullToReduced.at(full);
}

void Transcription::bounds(double* xl, double* xu, double* gl, double* gu) const {
  for (int i = 0; i < impl_->n; ++i) {
    xl[i] = impl_->lbFull[impl_->reducedToFull[i]];
    xu[i] = impl_->ubFull[impl_->reducedToFull[i]];
  }
  std::copy(impl_->gl.begin(), impl_->gl.end(), gl);
  std::copy(impl_->gu.begin(), impl_->gu.end(), gu);
}

void Transcription::initialPoint(double* x) const {
  for (int i = 0; i < impl_->n; ++i) x[i] = impl_->guessFull[impl_->reducedToFull[i]];
}

void Transcription::setGuessFromProblem() {
  auto& d = *impl_;
  d.guessFull = d.lbFull;
  for (size_t k = 0; k < d.phases.size(); ++k) {
    const Phase& ph = d.prob.phases[k];
    const PhaseWork& w = d.phases[k];
    for (int j = 0; j < w.N; ++j) {
      const double s = (*w.tau)[j];
      d.guessFull.segment(w.offset + j * w.stride, w.nx) =
          (1 - s) * ph.guessInitial + s * ph.guessFinal;
      d.guessFull.segment(w.offset + j * w.stride + w.nx, w.nu) = ph.guessControl;
    }
    d.guessFull[w.tIndex] = ph.guessDuration;
  }
  d.guessFull.segment(d.pOffset, d.np) = d.prob.parameterGuess;
  // fixed variables keep their fixed value
  for (int i = 0; i < d.nFull; ++i)
    if (d.fullToReduced[i] < 0) d.guessFull[i] = d.lbFull[i];
}

void Transcription::setGuess(const Trajectory& guess) {
  setGuessFromProblem();
  auto& d = *impl_;
  for (size_t k = 0; k < d.phases.size() && k < guess.phases.size(); ++k) {
    const auto& gp = guess.phases[k];
    const PhaseWork& w = d.phases[k];
    if (gp.nx() != w.nx || gp.nu() != w.nu || gp.gridPoints() < 2) continue;
    Eigen::VectorXd x(w.nx), u(w.nu);
    for (int j = 0; j < w.N; ++j) {
      const double t = gp.times.front() + (*w.tau)[j] * gp.duration();
      gp.state(t, x);
      gp.control(t, u);
      d.guessFull.segment(w.offset + j * w.stride, w.nx) = x;
      d.guessFull.segment(w.offset + j * w.stride + w.nx, w.nu) = u;
    }
    d.guessFull[w.tIndex] = gp.duration();
  }
  if (guess.parameters.size() == d.np) d.guessFull.segment(d.pOffset, d.np) = guess.parameters;
  for (int i = 0; i < d.nFull; ++i)
    if (d.fullToReduced[i] < 0) d.guessFull[i] = d.lbFull[i];
}

namespace {

// The weight of node j of a normalised grid tau: half the lengths of the intervals beside it,
// the share of an integral over the phase that a node's value carries.
double nodeWeight(const std::vector<double>& tau, int j) {
  const int N = static_cast<int>(tau.size());
  return 0.5 * ((j > 0 ? tau[j] - tau[j - 1] : 0.0) + (j + 1 < N ? tau[j + 1] - tau[j] : 0.0));
}

// Linear interpolation at s of the values v(i) given at increasing abscissae a(i), i < count,
// held constant beyond the ends.
template <class Abscissa, class Value>
double interpolateAt(double s, int count, Abscissa a, Value v) {
  if (count == 1 || s <= a(0)) return v(0);
  if (s >= a(count - 1)) return v(count - 1);
  int lo = 0, hi = count - 1;
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    (a(mid) <= s ? lo : hi) = mid;
  }
  const double r = (s - a(lo)) / (a(hi) - a(lo));
  return (1 - r) * v(lo) + r * v(hi);
}

}  // namespace

bool Transcription::setMultiplierGuess(const Transcription& previous, const SolveReport& result) {
  const auto& o = *previous.impl_;
  auto& d = *impl_;
  if (&o.prob != &d.prob && (o.phases.size() != d.phases.size() || o.np != d.np))
    throw std::invalid_argument("setMultiplierGuess: the transcriptions are of other problems");
  if (static_cast<int>(result.multipliers.size()) != o.m ||
      static_cast<int>(result.lowerBoundMultipliers.size()) != o.n ||
      static_cast<int>(result.upperBoundMultipliers.size()) != o.n)
    return false;
  d.guessLambda.assign(d.m, 0.0);
  d.guessZL.assign(d.n, 0.0);
  d.guessZU.assign(d.n, 0.0);
  // bound multipliers by full index (0 for fixed variables)
  auto oldBound = [&](const std::vector<double>& z, int full) {
    const int r = o.fullToReduced[full];
    return r < 0 ? 0.0 : z[r];
  };
  auto setBound = [&](int full, double zl, double zu) {
    const int r = d.fullToReduced[full];
    if (r < 0) return;
    d.guessZL[r] = zl;
    d.guessZU[r] = zu;
  };
  for (size_t k = 0; k < d.phases.size(); ++k) {
    const PhaseWork& w = d.phases[k];
    const PhaseWork& ow = o.phases[k];
    const std::vector<double>& tau = *w.tau;
    const std::vector<double>& otau = *ow.tau;
    const int N = w.N, oN = ow.N;
    auto nodeTau = [&](int j) { return otau[j]; };
    // grid values' bounds and path constraints: densities (multiplier / node weight),
    // interpolated in normalised time, times the new node's weight
    for (int j = 0; j < N; ++j) {
      const double s = tau[j], weight = nodeWeight(tau, j);
      for (int i = 0; i < w.stride; ++i) {
        auto density = [&](const std::vector<double>& z) {
          return interpolateAt(s, oN, nodeTau, [&](int oj) {
            const double ow8 = nodeWeight(otau, oj);
            return ow8 > 0 ? oldBound(z, ow.offset + oj * ow.stride + i) / ow8 : 0.0;
          });
        };
        setBound(w.offset + j * w.stride + i, weight * density(result.lowerBoundMultipliers),
                 weight * density(result.upperBoundMultipliers));
      }
      for (size_t c = 0; c < w.path.size(); ++c) {
        const Block& b = w.path[c].blocks[j];
        for (int r = 0; r < b.rows; ++r)
          d.guessLambda[b.row0 + r] =
              weight * interpolateAt(s, oN, nodeTau, [&](int oj) {
                const double ow8 = nodeWeight(otau, oj);
                return ow8 > 0 ? result.multipliers[ow.path[c].blocks[oj].row0 + r] / ow8 : 0.0;
              });
      }
    }
    // defects: the multipliers approximate the costate, interpolated between interval midpoints
    auto oldMid = [&](int oj) { return 0.5 * (otau[oj] + otau[oj + 1]); };
    for (int j = 0; j + 1 < N; ++j)
      for (int i = 0; i < w.nx; ++i)
        d.guessLambda[w.defectRow + j * w.nx + i] = interpolateAt(
            0.5 * (tau[j] + tau[j + 1]), oN - 1, oldMid,
            [&](int oj) { return result.multipliers[ow.defectRow + oj * ow.nx + i]; });
    // the phase's end constraints and its duration's bounds stay where they are
    using Lists = std::pair<const std::vector<ConstraintWork>*, const std::vector<ConstraintWork>*>;
    for (const Lists& lists : {Lists{&w.initial, &ow.initial}, Lists{&w.final, &ow.final}}) {
      for (size_t c = 0; c < lists.first->size(); ++c) {
        const Block& b = (*lists.first)[c].blocks[0];
        const Block& ob = (*lists.second)[c].blocks[0];
        for (int r = 0; r < b.rows; ++r)
          d.guessLambda[b.row0 + r] = result.multipliers[ob.row0 + r];
      }
    }
    setBound(w.tIndex, oldBound(result.lowerBoundMultipliers, ow.tIndex),
             oldBound(result.upperBoundMultipliers, ow.tIndex));
  }
  for (size_t l = 0; l < d.links.size(); ++l)
    for (size_t r = 0; r < d.links[l].toCol.size(); ++r)
      d.guessLambda[d.links[l].row0 + r] = result.multipliers[o.links[l].row0 + r];
  for (int i = 0; i < d.np; ++i)
    setBound(d.pOffset + i, oldBound(result.lowerBoundMultipliers, o.pOffset + i),
             oldBound(result.upperBoundMultipliers, o.pOffset + i));
  return true;
}

bool Transcription::hasInitialMultipliers() const {
  return !impl_->guessLambda.empty();
}

bool Transcription::initialMultipliers(double* zL, double* zU, double* lambda) const {
  const auto& d = *impl_;
  if (d.guessLambda.empty()) return false;
  std::copy(d.guessZL.begin(), d.guessZL.end(), zL);
  std::copy(d.guessZU.begin(), d.guessZU.end(), zU);
  std::copy(d.guessLambda.begin(), d.guessLambda.end(), lambda);
  return true;
}

bool Transcription::objective(const double* x, bool newX, double& f) {
  auto& d = *impl_;
  d.setPoint(x, newX);
  f = 0.0;
  bool needValues = false;
  for (const auto& ph : d.prob.phases) needValues = needValues || !ph.lagrangeCosts.empty();
  if (needValues && d.scheme == CollocationScheme::HermiteSimpson) d.computeValues();
  for (size_t k = 0; k < d.phases.size(); ++k) {
    Phase& ph = d.prob.phases[k];
    PhaseWork& w = d.phases[k];
    const double Tk = d.T(w);
    for (auto& c : ph.mayerCosts) f += c->eval(Tk, d.xSeg(w, w.N - 1), d.pSeg());
    const auto& tau = *w.tau;
    for (auto& c : ph.lagrangeCosts) {
      for (int j = 0; j + 1 < w.N; ++j) {
        const double h = Tk * (tau[j + 1] - tau[j]);
        const double L0 = c->eval(Tk * tau[j], d.xSeg(w, j), d.uSeg(w, j), d.pSeg());
        const double L1 = c->eval(Tk * tau[j + 1], d.xSeg(w, j + 1), d.uSeg(w, j + 1), d.pSeg());
        if (d.scheme == CollocationScheme::Trapezoidal) {
          f += h / 2 * (L0 + L1);
        } else {
          const double Lm =
              c->eval(Tk * 0.5 * (tau[j] + tau[j + 1]), w.Xm.col(j), w.Um.col(j), d.pSeg());
          f += h / 6 * (L0 + 4 * Lm + L1);
        }
      }
    }
  }
  return std::isfinite(f);
}

bool Transcription::gradient(const double* x, bool newX, double* grad) {
  auto& d = *impl_;
  d.setPoint(x, newX);
  bool needJac = false;
  for (const auto& ph : d.prob.phases) needJac = needJac || !ph.lagrangeCosts.empty();
  if (needJac && d.scheme == CollocationScheme::HermiteSimpson) d.computeJacobians();
  auto& gf = d.gradFull;
  gf.setZero();
  auto gp = gf.segment(d.pOffset, d.np);
  for (size_t k = 0; k < d.phases.size(); ++k) {
    Phase& ph = d.prob.phases[k];
    PhaseWork& w = d.phases[k];
    const double Tk = d.T(w);
    const auto& tau = *w.tau;
    auto gx = [&](int j) { return gf.segment(w.offset + j * w.stride, w.nx); };
    auto gu = [&](int j) { return gf.segment(w.offset + j * w.stride + w.nx, w.nu); };
    for (auto& c : ph.mayerCosts) {
      double dT = 0;
      c->gradient(Tk, d.xSeg(w, w.N - 1), d.pSeg(), dT, w.dx, w.dp);
      gf[w.tIndex] += dT;
      gx(w.N - 1) += w.dx;
      gp += w.dp;
    }
    for (auto& c : ph.lagrangeCosts) {
      for (int j = 0; j + 1 < w.N; ++j) {
        const double dtau = tau[j + 1] - tau[j], h = Tk * dtau;
        const double wEnd = d.scheme == CollocationScheme::Trapezoidal ? 0.5 : 1.0 / 6;
        // end points
        for (int e = 0; e < 2; ++e) {
          const int node = j + e;
          double Lt = 0;
          const double L = c->gradient(Tk * tau[node], d.xSeg(w, node), d.uSeg(w, node), d.pSeg(),
                                       w.Lx, w.Lu, w.Lp, Lt);
          gx(node) += (wEnd * h) * w.Lx;
          gu(node) += (wEnd * h) * w.Lu;
          gp += (wEnd * h) * w.Lp;
          gf[w.tIndex] += wEnd * dtau * L + wEnd * h * Lt * tau[node];
        }
        if (d.scheme == CollocationScheme::Trapezoidal) continue;
        // midpoint, through x_m = (x_j + x_{j+1})/2 + h/8 (f_j - f_{j+1})
        const double taum = 0.5 * (tau[j] + tau[j + 1]);
        double Lt = 0;
        const double Lm =
            c->gradient(Tk * taum, w.Xm.col(j), w.Um.col(j), d.pSeg(), w.Lxm, w.Lum, w.Lpm, Lt);
        const double wm = 4 * h / 6;
        const auto& a = w.Lxm;
        gx(j).noalias() += wm * 0.5 * a;
        gx(j).noalias() += (wm * h / 8) * (w.Jx[j].transpose() * a);
        gx(j + 1).noalias() += wm * 0.5 * a;
        gx(j + 1).noalias() -= (wm * h / 8) * (w.Jx[j + 1].transpose() * a);
        gu(j).noalias() += wm * 0.5 * w.Lum;
        gu(j).noalias() += (wm * h / 8) * (w.Ju[j].transpose() * a);
        gu(j + 1).noalias() += wm * 0.5 * w.Lum;
        gu(j + 1).noalias() -= (wm * h / 8) * (w.Ju[j + 1].transpose() * a);
        if (d.np > 0) {
          gp += wm * w.Lpm;
          gp.noalias() += (wm * h / 8) * (w.Jp[j].transpose() * a);
          gp.noalias() -= (wm * h / 8) * (w.Jp[j + 1].transpose() * a);
        }
        double dxmdT = (dtau / 8) * a.dot(w.F.col(j) - w.F.col(j + 1));
        if (w.timeDependent)
          dxmdT += (h / 8) * a.dot(tau[j] * w.Ft.col(j) - tau[j + 1] * w.Ft.col(j + 1));
        gf[w.tIndex] += 4 * dtau / 6 * Lm + wm * (dxmdT + Lt * taum);
      }
    }
  }
  for (int i = 0; i < d.n; ++i) grad[i] = gf[d.reducedToFull[i]];
  return gf.allFinite();
}

bool Transcription::constraints(const double* x, bool newX, double* gptr) {
  auto& d = *impl_;
  d.setPoint(x, newX);
  d.computeValues();
  Eigen::Map<Eigen::VectorXd> g(gptr, d.m);
  for (size_t k = 0; k < d.phases.size(); ++k) {
    PhaseWork& w = d.phases[k];
    const double Tk = d.T(w);
    const auto& tau = *w.tau;
    for (int j = 0; j + 1 < w.N; ++j) {
      const double h = Tk * (tau[j + 1] - tau[j]);
      auto row = g.segment(w.defectRow + j * w.nx, w.nx);
      if (d.scheme == CollocationScheme::Trapezoidal)
        row = d.xSeg(w, j + 1) - d.xSeg(w, j) - (h / 2) * (w.F.col(j) + w.F.col(j + 1));
      else
        row = d.xSeg(w, j + 1) - d.xSeg(w, j) -
              (h / 6) * (w.F.col(j) + 4 * w.Fm.col(j) + w.F.col(j + 1));
    }
    auto evalList = [&](std::vector<ConstraintWork>& list, int first) {
      for (auto& cw : list)
        for (size_t b = 0; b < cw.blocks.size(); ++b) {
          const int j = first + static_cast<int>(b);
          cw.c->eval(Tk * tau[j], d.xSeg(w, j), d.uSeg(w, j), d.pSeg(),
                     g.segment(cw.blocks[b].row0, cw.blocks[b].rows));
        }
    };
    evalList(w.path, 0);
    evalList(w.initial, 0);
    evalList(w.final, w.N - 1);
  }
  for (size_t l = 0; l < d.links.size(); ++l) {
    const auto& link = d.prob.linkages[l];
    const auto& lw = d.links[l];
    for (int r = 0; r < link.size(); ++r)
      g[lw.row0 + r] = d.z[lw.toCol[r]] - link.sign[r] * d.z[lw.fromCol[r]] - link.offset[r];
  }
  return g.allFinite();
}

void Transcription::jacobianStructure(int* rows, int* cols) const {
  std::copy(impl_->jacRows.begin(), impl_->jacRows.end(), rows);
  std::copy(impl_->jacCols.begin(), impl_->jacCols.end(), cols);
}

namespace {
template <class Derived>
void scatter(const Block& b, const Eigen::DenseBase<Derived>& B, double* values) {
  const double* src = B.derived().data();
  for (size_t i = 0; i < b.slot.size(); ++i)
    if (b.slot[i] >= 0) values[b.slot[i]] = src[i];
}
}  // namespace

bool Transcription::jacobianValues(const double* x, bool newX, double* values) {
  auto& d = *impl_;
  d.setPoint(x, newX);
  d.computeJacobians();
  bool finite = true;
  for (size_t k = 0; k < d.phases.size(); ++k) {
    PhaseWork& w = d.phases[k];
    const double Tk = d.T(w);
    const auto& tau = *w.tau;
    for (int j = 0; j + 1 < w.N; ++j) {
      d.fillDefectBlock(w, j);
      finite = finite && w.B.allFinite();
      scatter(w.defectBlocks[j], w.B, values);
    }
    auto jacList = [&](std::vector<ConstraintWork>& list, int first) {
      for (auto& cw : list) {
        const int s = w.stride;
        for (size_t b = 0; b < cw.blocks.size(); ++b) {
          const int j = first + static_cast<int>(b);
          cw.c->jacobian(Tk * tau[j], d.xSeg(w, j), d.uSeg(w, j), d.pSeg(), cw.G.leftCols(w.nx),
                         cw.G.middleCols(w.nx, w.nu), cw.G.rightCols(d.np), cw.Gt);
          if (cw.usesT) cw.G.col(s) = tau[j] * cw.Gt;
          finite = finite && cw.G.allFinite();
          scatter(cw.blocks[b], cw.G, values);
        }
      }
    };
    jacList(w.path, 0);
    jacList(w.initial, 0);
    jacList(w.final, w.N - 1);
  }
  for (size_t l = 0; l < d.links.size(); ++l) {
    const auto& link = d.prob.linkages[l];
    const auto& lw = d.links[l];
    for (int r = 0; r < link.size(); ++r) {
      if (lw.toSlot[r] >= 0) values[lw.toSlot[r]] = 1.0;
      if (lw.fromSlot[r] >= 0) values[lw.fromSlot[r]] = -link.sign[r];
    }
  }
  return finite;
}

void Transcription::setCentralHessianDifferences(bool central) {
  impl_->centralDifferences = central;
}
bool Transcription::hasHessian() const {
  return impl_->hessian != HessianOption::LimitedMemory;
}
int Transcription::hessianNonZeros() const {
  return static_cast<int>(impl_->hessRows.size());
}
void Transcription::hessianStructure(int* rows, int* cols) const {
  std::copy(impl_->hessRows.begin(), impl_->hessRows.end(), rows);
  std::copy(impl_->hessCols.begin(), impl_->hessCols.end(), cols);
}

namespace {

// Adds the lower triangle of the dense symmetric block M (dim x dim) through its slot table.
void scatterLower(const int* slots, const Eigen::MatrixXd& M, double* values) {
  const int dim = static_cast<int>(M.rows());
  for (int b = 0; b < dim; ++b)
    for (int a = b; a < dim; ++a) {
      const int slot = slots[b * dim + a];
      if (slot >= 0) values[slot] += M(a, b);
    }
}

// values[slots] += the lower triangle of Dᵀ H D, with only the first k rows and columns of the
// symmetric H (s × s) non-zero, D s × c, slots c × c column-major (-1: not stored); HD is
// workspace (at least k × c). False if a result is not finite. Hand loops: the blocks are small
// (c = 2s), D has many zeros, and only the lower triangle is needed.
bool addLowerCongruence(const Eigen::MatrixXd& H, const Eigen::MatrixXd& D, int k,
                        Eigen::MatrixXd& HD, const int* slots, double* values) {
  const int c = static_cast<int>(D.cols());
  productSkippingZeros(H.topLeftCorner(k, k), D.topRows(k), HD.topRows(k));
  bool finite = true;
  for (int b = 0; b < c; ++b) {
    const double* hd = HD.col(b).data();
    for (int a = b; a < c; ++a) {
      const int slot = slots[b * c + a];
      if (slot < 0) continue;
      const double* da = D.col(a).data();
      double sum = 0.0;
      for (int r = 0; r < k; ++r) sum += da[r] * hd[r];
      finite = finite && std::isfinite(sum);
      values[slot] += sum;
    }
  }
  return finite;
}

// Step of a difference in a variable of value v: eps^(1/2) forward, eps^(1/3) central, relative
// to 1 + |v|, rounded so that v + step is exact.
double differenceStep(double v, bool central) {
  const double e = (central ? 6.0555e-6 : 1.4901e-8) * (1.0 + std::abs(v));
  const volatile double shifted = v + e;
  return shifted - v;
}

// H (s x s, s = nx + nu) = the symmetric part of d grad / d[x; u] at (x, u), by forward or
// central differences of grad(xs, us, out) (out: dim s) along the coordinates in `dirs`. Entries
// with one coordinate in dirs come from its difference column; entries with none are zero.
// `base`, if given, is grad at (x, u) (saves one call for forward differences). Uses hw.xs,
// hw.us, hw.g0, hw.g1.
template <class X, class U, class Grad>
void differenceHessian(HessianPhaseWork& hw, const X& x, const U& u, const Directions& dirs,
                       bool central, Eigen::MatrixXd& H, Grad&& grad,
                       const Eigen::VectorXd* base = nullptr) {
  const int nx = static_cast<int>(hw.xs.size());
  const int s = static_cast<int>(H.rows());
  hw.xs = x;
  hw.us = u;
  const Eigen::VectorXd& g0 = base && !central ? *base : hw.g0;
  if (!central && !base) grad(hw.xs, hw.us, hw.g0);
  H.setZero();
  for (int c : dirs.list) {
    double& v = c < nx ? hw.xs[c] : hw.us[c - nx];
    const double v0 = v, e = differenceStep(v0, central);
    v = v0 + e;
    grad(hw.xs, hw.us, hw.g1);
    if (central) {
      v = v0 - e;
      grad(hw.xs, hw.us, hw.g0);
      H.col(c) = (hw.g1 - hw.g0) / (2 * e);
    } else {
      H.col(c) = (hw.g1 - g0) / e;
    }
    v = v0;
  }
  for (int b = 0; b < s; ++b)
    for (int a = b + 1; a < s; ++a) {
      if (dirs.mask[a] && dirs.mask[b])
        H(a, b) = H(b, a) = 0.5 * (H(a, b) + H(b, a));
      else if (dirs.mask[b])
        H(b, a) = H(a, b);
      else if (dirs.mask[a])
        H(a, b) = H(b, a);
    }
}

}  // namespace

bool Transcription::hessianValues(const double* x, bool newX, double sigma, const double* lambda,
                                  bool /*newLambda*/, double* values) {
  auto& d = *impl_;
  if (d.hessian == HessianOption::LimitedMemory) return false;
  const bool central = d.centralDifferences;
  const bool exact = d.hessian == HessianOption::Exact;
  std::fill(values, values + d.hessRows.size(), 0.0);

  // columns of the durations and parameters: differences of the NLP's Lagrangian gradient
  auto lagrangianGradient = [&](Eigen::VectorXd& out) {
    bool ok = gradient(d.xPert.data(), true, out.data());
    ok = jacobianValues(d.xPert.data(), false, d.jacScratch.data()) && ok;
    out *= sigma;
    for (int k = 0; k < d.nnz; ++k) out[d.jacCols[k]] += d.jacScratch[k] * lambda[d.jacRows[k]];
    return ok;
  };
  bool ok = true;
  d.setPoint(x, newX);
  d.computeJacobians();

  // state and control blocks: node Hessians of f (accumulated multipliers), midpoint chain rule
  const bool hs = d.scheme == CollocationScheme::HermiteSimpson;
  for (size_t k = 0; k < d.phases.size(); ++k) {
    PhaseWork& w = d.phases[k];
    HessianPhaseWork& hw = d.hessPhases[k];
    Phase& ph = d.prob.phases[k];
    Dynamics& dyn = *ph.dynamics;
    const int nx = w.nx, nu = w.nu, s = w.stride;
    const double Tk = d.T(w);
    const auto& tau = *w.tau;
    const auto p = d.pSeg();
    const bool costs = !ph.lagrangeCosts.empty() && sigma != 0.0;
    // grad = [Jx' wt; Ju' wt] of f at time t; Jx, Ju: the cached Jacobians at (xn, un)
    auto dynamicsHessian = [&](double t, const auto& xn, const auto& un, const auto& wt,
                               const Eigen::MatrixXd& Jx, const Eigen::MatrixXd& Ju,
                               Eigen::MatrixXd& H) {
      if (wt.isZero(0.0)) {
        H.setZero();
        return;
      }
      if (exact) {
        dyn.weightedHessian(t, xn, un, p, wt, Jx, Ju, H);
        return;
      }
      hw.gBase.head(nx).noalias() = Jx.transpose() * wt;
      hw.gBase.tail(nu).noalias() = Ju.transpose() * wt;
      differenceHessian(
          hw, xn, un, hw.dynamics, central, H,
          [&](const Eigen::VectorXd& xs, const Eigen::VectorXd& us, Eigen::VectorXd& out) {
            dyn.jacobian(t, xs, us, p, hw.fs, hw.Jxs, hw.Jus, hw.Jps);
            out.head(nx).noalias() = hw.Jxs.transpose() * wt;
            out.tail(nu).noalias() = hw.Jus.transpose() * wt;
          },
          &hw.gBase);
      dyn.addWeightedHessianRest(t, xn, un, p, wt, Jx, Ju, H);
    };
    // H += weight * sum of the Lagrange-cost Hessians at (t, xn, un)
    auto addCostHessians = [&](double t, const auto& xn, const auto& un, double weight,
                               Eigen::MatrixXd& H) {
      for (auto& c : ph.lagrangeCosts) {
        if (!c->hessian(t, xn, un, p, hw.Hc))
          differenceHessian(
              hw, xn, un, hw.all, central, hw.Hc,
              [&](const Eigen::VectorXd& xs, const Eigen::VectorXd& us, Eigen::VectorXd& out) {
                double Lt = 0;
                c->gradient(t, xs, us, p, hw.Lx, hw.Lu, hw.Lp, Lt);
                out.head(nx) = hw.Lx;
                out.tail(nu) = hw.Lu;
              });
        H += weight * hw.Hc;
      }
    };
    hw.W.setZero();
    hw.costW.setZero();
    // The duration column in closed form (hw.exactDuration). Every term of the phase's
    // Lagrangian is h = T Δτ times a function of the grid values, or (Hermite-Simpson) of the
    // midpoint y_m, whose x_m = (x_j + x_j+1)/2 + h/8 d (d = f_j - f_j+1) depends on h too. Per
    // interval, with m(y) = -(2/3) lam' f(y) + sigma (2/3) sum L(y) and its gradient g = dm/dy:
    //   d2/dh dz_j:  the node terms' gradients (through WT, costWT), D_j' (g + (h/8) m_yx d)
    //                + (h/8) J_j' m_x (and for z_j+1 the same with -d, D_j+1),
    //   d2/dh2:      2 m_x' d/8 + h (d/8)' m_xx (d/8),
    // times Δτ (d/dT = Δτ d/dh); D = dy_m/dz as below, h m_yy = Hm, h m_x = hw.a.
    const bool exactT = hw.exactDuration;
    if (exactT) {
      hw.tCol.setZero();
      hw.WT.setZero();
      hw.costWT.setZero();
      hw.tt = 0.0;
    }
    for (int j = 0; j + 1 < w.N; ++j) {
      const Eigen::Map<const Eigen::VectorXd> lam(lambda + w.defectRow + j * nx, nx);
      const double dtau = tau[j + 1] - tau[j], h = Tk * dtau;
      if (!hs) {
        hw.W.col(j) -= (h / 2) * lam;
        hw.W.col(j + 1) -= (h / 2) * lam;
        hw.costW[j] += sigma * h / 2;
        hw.costW[j + 1] += sigma * h / 2;
        if (exactT) {
          hw.WT.col(j) -= (dtau / 2) * lam;
          hw.WT.col(j + 1) -= (dtau / 2) * lam;
          hw.costWT[j] += sigma * dtau / 2;
          hw.costWT[j + 1] += sigma * dtau / 2;
        }
        continue;
      }
      // the midpoint terms -(2h/3) lam' f(y_m) + sigma (2h/3) sum L(y_m), y_m = [x_m; u_m]
      const double tm = Tk * 0.5 * (tau[j] + tau[j + 1]);
      hw.mu = (-2 * h / 3) * lam;
      hw.a.noalias() = w.Jxm[j].transpose() * hw.mu;  // gradient in x_m
      if (exactT) {
        hw.gm.head(nx).noalias() = w.Jxm[j].transpose() * ((-2.0 / 3) * lam);
        hw.gm.tail(nu).noalias() = w.Jum[j].transpose() * ((-2.0 / 3) * lam);
      }
      dynamicsHessian(tm, w.Xm.col(j), w.Um.col(j), hw.mu, w.Jxm[j], w.Jum[j], hw.Hm);
      if (costs) {
        for (auto& c : ph.lagrangeCosts) {
          double Lt = 0;
          c->gradient(tm, w.Xm.col(j), w.Um.col(j), p, hw.Lx, hw.Lu, hw.Lp, Lt);
          hw.a += (sigma * 2 * h / 3) * hw.Lx;
          if (exactT) {
            hw.gm.head(nx) += (sigma * 2.0 / 3) * hw.Lx;
            hw.gm.tail(nu) += (sigma * 2.0 / 3) * hw.Lu;
          }
        }
        addCostHessians(tm, w.Xm.col(j), w.Um.col(j), sigma * 2 * h / 3, hw.Hm);
      }
      // x_m = (x_j + x_j+1)/2 + h/8 (f_j - f_j+1): its second derivatives go to the grid nodes
      hw.W.col(j) += (-h / 6) * lam + (h / 8) * hw.a;
      hw.W.col(j + 1) += (-h / 6) * lam - (h / 8) * hw.a;
      hw.costW[j] += sigma * h / 6;
      hw.costW[j + 1] += sigma * h / 6;
      // D = d y_m / d[x_j u_j x_j+1 u_j+1]; the block is D' Hm D
      auto& D = hw.D;
      D.block(0, 0, nx, nx) = (h / 8) * w.Jx[j];
      D.block(0, 0, nx, nx).diagonal().array() += 0.5;
      D.block(0, nx, nx, nu) = (h / 8) * w.Ju[j];
      D.block(0, s, nx, nx) = (-h / 8) * w.Jx[j + 1];
      D.block(0, s, nx, nx).diagonal().array() += 0.5;
      D.block(0, s + nx, nx, nu) = (-h / 8) * w.Ju[j + 1];
      D.block(nx, nx, nu, nu).diagonal().setConstant(0.5);
      D.block(nx, s + nx, nu, nu).diagonal().setConstant(0.5);
      if (exactT) {
        hw.WT.col(j) += (-dtau / 6) * lam + (dtau / 8) * hw.a;
        hw.WT.col(j + 1) += (-dtau / 6) * lam - (dtau / 8) * hw.a;
        hw.costWT[j] += sigma * dtau / 6;
        hw.costWT[j + 1] += sigma * dtau / 6;
        hw.dd = w.F.col(j) - w.F.col(j + 1);
        hw.e = hw.gm;
        hw.e.noalias() += (1.0 / 8) * (hw.Hm.leftCols(nx) * hw.dd);
        hw.DtE.noalias() = D.transpose() * hw.e;
        hw.tCol.segment(static_cast<Eigen::Index>(j) * s, 2 * s) += dtau * hw.DtE;
        // h (d/8)' m_xx (d/8) = (d/8)' (e_x - g_x)
        hw.tt +=
            dtau * dtau *
            (0.25 * hw.gm.head(nx).dot(hw.dd) + 0.125 * hw.dd.dot(hw.e.head(nx) - hw.gm.head(nx)));
      }
      // usual case (f linear in u, no control terms in the midpoint costs): the u rows of D
      // meet only zeros of Hm, which is symmetric
      const int k = hw.Hm.bottomRows(nu).isZero(0.0) ? nx : s;
      ok = addLowerCongruence(hw.Hm, D, k, hw.HD,
                              hw.intervalSlots.data() + static_cast<size_t>(j) * 4 * s * s,
                              values) &&
           ok;
    }
    for (int j = 0; j < w.N; ++j) {
      const double t = Tk * tau[j];
      // constraints linear in the dynamics' secondary outputs: their weights join the dynamics'
      // evaluation
      bool viaDynamics = false;
      if (hw.nu.size() > 0) {
        hw.nu.setZero();
        auto gather = [&](std::vector<ConstraintWork>& list, int b) {
          for (auto& cw : list) {
            if (!cw.viaDynamics) continue;
            const Block& blk = cw.blocks[b];
            const Eigen::Map<const Eigen::VectorXd> lc(lambda + blk.row0, blk.rows);
            cw.c->addOutputWeights(lc, hw.nu);
          }
        };
        gather(w.path, j);
        if (j == 0) gather(w.initial, 0);
        if (j == w.N - 1) gather(w.final, 0);
        viaDynamics = !hw.nu.isZero(0.0);
      }
      if (viaDynamics)
        dyn.weightedHessianWithOutputs(t, d.xSeg(w, j), d.uSeg(w, j), p, hw.W.col(j), hw.nu,
                                       w.Jx[j], w.Ju[j], hw.Hn);
      else
        dynamicsHessian(t, d.xSeg(w, j), d.uSeg(w, j), hw.W.col(j), w.Jx[j], w.Ju[j], hw.Hn);
      if (costs && hw.costW[j] != 0.0)
        addCostHessians(t, d.xSeg(w, j), d.uSeg(w, j), hw.costW[j], hw.Hn);
      // point constraints: differences of G' lam_c
      auto addConstraints = [&](std::vector<ConstraintWork>& list, int b) {
        for (auto& cw : list) {
          if (cw.viaDynamics) continue;  // in hw.Hn with the dynamics
          const Block& blk = cw.blocks[b];
          const Eigen::Map<const Eigen::VectorXd> lc(lambda + blk.row0, blk.rows);
          if (lc.isZero(0.0)) continue;
          if (exact && cw.c->hasWeightedHessian()) {
            cw.c->weightedHessian(t, d.xSeg(w, j), d.uSeg(w, j), p, lc, hw.Hc);
            hw.Hn += hw.Hc;
            continue;
          }
          if (cw.hessianDirections.list.empty()) continue;
          differenceHessian(
              hw, d.xSeg(w, j), d.uSeg(w, j), cw.hessianDirections, central, hw.Hc,
              [&](const Eigen::VectorXd& xs, const Eigen::VectorXd& us, Eigen::VectorXd& out) {
                cw.c->jacobian(t, xs, us, p, cw.G.leftCols(nx), cw.G.middleCols(nx, nu),
                               cw.G.rightCols(d.np), cw.Gt);
                out.head(nx).noalias() = cw.G.leftCols(nx).transpose() * lc;
                out.tail(nu).noalias() = cw.G.middleCols(nx, nu).transpose() * lc;
              });
          hw.Hn += hw.Hc;
        }
      };
      if (!w.path.empty()) addConstraints(w.path, j);
      if (j == 0) addConstraints(w.initial, 0);
      if (j == w.N - 1) addConstraints(w.final, 0);
      if (j == w.N - 1 && sigma != 0.0)
        for (auto& c : ph.mayerCosts) {
          hw.Hc.setZero();
          if (!c->hessian(Tk, d.xSeg(w, j), p, hw.Hc.topLeftCorner(nx, nx)))
            differenceHessian(
                hw, d.xSeg(w, j), d.uSeg(w, j), hw.states, central, hw.Hc,
                [&](const Eigen::VectorXd& xs, const Eigen::VectorXd&, Eigen::VectorXd& out) {
                  double dT = 0;
                  c->gradient(Tk, xs, p, dT, hw.dx, hw.dp);
                  out.head(nx) = hw.dx;
                  out.tail(nu).setZero();
                });
          hw.Hn += sigma * hw.Hc;
        }
      ok = ok && hw.Hn.allFinite();
      scatterLower(hw.nodeSlots.data() + static_cast<size_t>(j) * s * s, hw.Hn, values);
      if (exactT) {
        // the node's share of the duration column: d/dT of W' f and costW L at the node
        auto col = hw.tCol.segment(static_cast<Eigen::Index>(j) * s, s);
        col.head(nx).noalias() += w.Jx[j].transpose() * hw.WT.col(j);
        col.tail(nu).noalias() += w.Ju[j].transpose() * hw.WT.col(j);
        if (costs && hw.costWT[j] != 0.0)
          for (auto& c : ph.lagrangeCosts) {
            double Lt = 0;
            c->gradient(t, d.xSeg(w, j), d.uSeg(w, j), p, hw.Lx, hw.Lu, hw.Lp, Lt);
            col.head(nx) += hw.costWT[j] * hw.Lx;
            col.tail(nu) += hw.costWT[j] * hw.Lu;
          }
        if (j == w.N - 1 && sigma != 0.0)
          for (auto& c : ph.mayerCosts) {
            double HTT = 0.0;
            c->durationHessian(Tk, d.xSeg(w, j), p, HTT, hw.dx);
            hw.tt += sigma * HTT;
            col.head(nx) += sigma * hw.dx;
          }
      }
    }
    if (exactT) {
      ok = ok && hw.tCol.allFinite() && std::isfinite(hw.tt);
      for (Eigen::Index f = 0; f < hw.tCol.size(); ++f)
        if (hw.tSlots[f] >= 0) values[hw.tSlots[f]] += hw.tCol[f];
      if (hw.tSlots.back() >= 0) values[hw.tSlots.back()] += hw.tt;
    }
  }

  // Columns of the durations and parameters: differences of the NLP's Lagrangian gradient. Done
  // last: the base point's gradient comes from the caches at x, and the perturbed evaluations
  // then overwrite them, so they are marked stale.
  // Exact mode takes the durations of hw.exactDuration phases from the closed form above.
  auto differenced = [&](const DenseColumn& col) {
    return col.phase < 0 || !d.hessPhases[col.phase].exactDuration;
  };
  bool anyDifferenced = false;
  for (const DenseColumn& col : d.denseColumns) anyDifferenced = anyDifferenced || differenced(col);
  if (anyDifferenced) {
    if (!central) {
      ok = gradient(x, false, d.lagB.data()) && ok;
      ok = jacobianValues(x, false, d.jacScratch.data()) && ok;
      d.lagB *= sigma;
      for (int k = 0; k < d.nnz; ++k)
        d.lagB[d.jacCols[k]] += d.jacScratch[k] * lambda[d.jacRows[k]];
    }
    d.xPert = Eigen::Map<const Eigen::VectorXd>(x, d.n);
    for (const DenseColumn& col : d.denseColumns) {
      if (!differenced(col)) continue;
      const double v0 = x[col.index], e = differenceStep(v0, central);
      d.xPert[col.index] = v0 + e;
      ok = lagrangianGradient(d.lagA) && ok;
      if (central) {
        d.xPert[col.index] = v0 - e;
        ok = lagrangianGradient(d.lagB) && ok;
      }
      d.xPert[col.index] = v0;
      const double div = central ? 2 * e : e;
      for (const auto& [r, slot] : col.entries) values[slot] += (d.lagA[r] - d.lagB[r]) / div;
    }
    d.pointPerturbed = true;  // the caches hold a perturbed point
  }
  return ok;
}

std::string Transcription::variableName(int i) const {
  const auto& d = *impl_;
  const int full = d.reducedToFull.at(i);
  if (full >= d.pOffset) return "p[" + std::to_string(full - d.pOffset) + "]";
  for (size_t k = 0; k < d.phases.size(); ++k) {
    const auto& w = d.phases[k];
    if (full > w.tIndex) continue;
    const std::string ph = "phase" + std::to_string(k) + ".";
    if (full == w.tIndex) return ph + "duration";
    const int j = (full - w.offset) / w.stride, r = (full - w.offset) % w.stride;
    const Phase& p = d.prob.phases[k];
    if (r < w.nx)
      return ph + (p.stateNames.empty() ? "x" + std::to_string(r) : p.stateNames[r]) + "[" +
             std::to_string(j) + "]";
    return ph +
           (p.controlNames.empty() ? "u" + std::to_string(r - w.nx) : p.controlNames[r - w.nx]) +
           "[" + std::to_string(j) + "]";
  }
  return SparseNlp::variableName(i);
}

std::string Transcription::constraintName(int i) const {
  const auto& d = *impl_;
  for (size_t k = 0; k < d.phases.size(); ++k) {
    const auto& w = d.phases[k];
    const int defects = (w.N - 1) * w.nx;
    if (i >= w.defectRow && i < w.defectRow + defects)
      return "phase" + std::to_string(k) + ".defect[" + std::to_string((i - w.defectRow) / w.nx) +
             "][" + std::to_string((i - w.defectRow) % w.nx) + "]";
    for (const auto* list : {&w.path, &w.initial, &w.final})
      for (const auto& cw : *list)
        for (size_t b = 0; b < cw.blocks.size(); ++b)
          if (i >= cw.blocks[b].row0 && i < cw.blocks[b].row0 + cw.blocks[b].rows)
            return "phase" + std::to_string(k) + "." + cw.c->name() + "[" + std::to_string(b) + "]";
  }
  for (size_t l = 0; l < d.links.size(); ++l)
    if (i >= d.links[l].row0 && i < d.links[l].row0 + d.prob.linkages[l].size())
      return d.prob.linkages[l].name + "[" + std::to_string(i - d.links[l].row0) + "]";
  return SparseNlp::constraintName(i);
}

NlpSizes Transcription::sizes() const {
  NlpSizes s = nlpSizes(*this);
  for (const auto& w : impl_->phases) s.gridPoints += w.N;
  return s;
}

Trajectory Transcription::trajectory(const double* x) {
  auto& d = *impl_;
  d.setPoint(x, true);
  d.computeValues();
  Trajectory t;
  double start = d.prob.startTime;
  for (size_t k = 0; k < d.phases.size(); ++k) {
    const Phase& ph = d.prob.phases[k];
    const PhaseWork& w = d.phases[k];
    TrajectoryPhase tp;
    tp.name = ph.name;
    tp.startTime = start;
    tp.stateNames = ph.stateNames;
    tp.controlNames = ph.controlNames;
    tp.contacts = ph.contacts;
    const double Tk = d.T(w);
    tp.states.resize(w.nx, w.N);
    tp.controls.resize(w.nu, w.N);
    for (int j = 0; j < w.N; ++j) {
      tp.times.push_back(start + Tk * (*w.tau)[j]);
      tp.states.col(j) = d.xSeg(w, j);
      tp.controls.col(j) = d.uSeg(w, j);
    }
    tp.stateDerivatives = w.F;
    start += Tk;
    t.phases.push_back(std::move(tp));
  }
  t.parameters = d.pSeg();
  t.parameterNames = d.prob.parameterNames;
  return t;
}

CollocationResult solveCollocation(OptimalControlProblem& problem,
                                   const CollocationOptions& options, const Trajectory* guess,
                                   const CollocationResult* warmStart) {
  auto solved =
      std::make_shared<Transcription>(problem, options.scheme, options.grids, options.hessian);
  Transcription& nlp = *solved;
  nlp.setCentralHessianDifferences(options.centralHessianDifferences);
  if (guess) nlp.setGuess(*guess);
  if (warmStart && warmStart->transcription && warmStart->report.converged)
    nlp.setMultiplierGuess(*warmStart->transcription, warmStart->report);
  CollocationResult result;
  if (options.hessian != HessianOption::LimitedMemory) {
    SolverOptions solver = options.solver;
    solver.set("hessian_approximation", "exact");
    result.report = solveWithIpopt(nlp, solver);
  } else {
    result.report = solveWithIpopt(nlp, options.solver);
  }
  result.report.sizes = nlp.sizes();
  if (!result.report.x.empty()) result.trajectory = nlp.trajectory(result.report.x.data());
  result.trajectory.converged = result.report.converged;
  result.trajectory.status = result.report.status;
  result.transcription = std::move(solved);
  return result;
}

}  // namespace colloco
