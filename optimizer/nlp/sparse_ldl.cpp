// Sparse LDLᵀ with a static, fixed-up AMD order (see sparse_ldl.hpp).
#include "colloco/nlp/sparse_ldl.hpp"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

// The dense kernels below are compiled twice where the compiler can dispatch at load time: for
// x86-64-v3 (AVX2 and FMA: four doubles per instruction) and for the baseline the build targets,
// so that one binary runs everywhere and uses the wider units where the processor has them.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define COLLOCO_WIDE_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define COLLOCO_WIDE_CLONES
#endif

namespace colloco {
namespace {

// y[r] -= sum over j < w of A[j * ld + r] * t[j], for r in [r0, r1): the columns of a dense
// column-major block combined four at a time (one pass over y per four columns); a group of
// columns whose weights are all zero is skipped.
COLLOCO_WIDE_CLONES void subtractColumns(const double* A, long ld, int w, const double* t, int r0,
                                         int r1, double* y) {
  int j = 0;
  for (; j + 4 <= w; j += 4) {
    const double t0 = t[j], t1 = t[j + 1], t2 = t[j + 2], t3 = t[j + 3];
    if (t0 == 0.0 && t1 == 0.0 && t2 == 0.0 && t3 == 0.0) continue;
    const double* a0 = A + j * ld;
    const double* a1 = a0 + ld;
    const double* a2 = a1 + ld;
    const double* a3 = a2 + ld;
    for (int r = r0; r < r1; ++r) y[r] -= (a0[r] * t0 + a1[r] * t1) + (a2[r] * t2 + a3[r] * t3);
  }
  for (; j < w; ++j) {
    const double tj = t[j];
    if (tj == 0.0) continue;
    const double* a = A + j * ld;
    for (int r = r0; r < r1; ++r) y[r] -= a[r] * tj;
  }
}

// The same for two targets at once, y0 with weights t0 and y1 with t1, sharing the loads of A.
COLLOCO_WIDE_CLONES void subtractColumns2(const double* A, long ld, int w, const double* t0,
                                          const double* t1, int r0, int r1, double* y0,
                                          double* y1) {
  int j = 0;
  for (; j + 4 <= w; j += 4) {
    const double p0 = t0[j], p1 = t0[j + 1], p2 = t0[j + 2], p3 = t0[j + 3];
    const double q0 = t1[j], q1 = t1[j + 1], q2 = t1[j + 2], q3 = t1[j + 3];
    if (p0 == 0.0 && p1 == 0.0 && p2 == 0.0 && p3 == 0.0 && q0 == 0.0 && q1 == 0.0 && q2 == 0.0 &&
        q3 == 0.0)
      continue;
    const double* a0 = A + j * ld;
    const double* a1 = a0 + ld;
    const double* a2 = a1 + ld;
    const double* a3 = a2 + ld;
    for (int r = r0; r < r1; ++r) {
      const double x0 = a0[r], x1 = a1[r], x2 = a2[r], x3 = a3[r];
      y0[r] -= (x0 * p0 + x1 * p1) + (x2 * p2 + x3 * p3);
      y1[r] -= (x0 * q0 + x1 * q1) + (x2 * q2 + x3 * q3);
    }
  }
  for (; j < w; ++j) {
    const double p = t0[j], q = t1[j];
    if (p == 0.0 && q == 0.0) continue;
    const double* a = A + j * ld;
    for (int r = r0; r < r1; ++r) {
      y0[r] -= a[r] * p;
      y1[r] -= a[r] * q;
    }
  }
}

}  // namespace

void SparseLdl::analyze(int n, int nnz, const int* rows, const int* cols, int indexBase) {
  if (n < 0 || nnz < 0) throw std::invalid_argument("SparseLdl: negative size");
  n_ = n;
  nnz_ = nnz;
  tripletRow_.resize(nnz);
  tripletCol_.resize(nnz);
  for (int t = 0; t < nnz; ++t) {
    const int r = rows[t] - indexBase, c = cols[t] - indexBase;
    if (r < 0 || r >= n || c < 0 || c >= n)
      throw std::invalid_argument("SparseLdl: entry " + std::to_string(t) + " at (" +
                                  std::to_string(rows[t]) + ", " + std::to_string(cols[t]) +
                                  ") is outside the " + std::to_string(n) + "×" +
                                  std::to_string(n) + " matrix");
    tripletRow_[t] = r;
    tripletCol_[t] = c;
  }
  // symmetric adjacency without the diagonal, duplicates removed
  std::vector<int> count(n + 1, 0);
  for (int t = 0; t < nnz; ++t)
    if (tripletRow_[t] != tripletCol_[t]) {
      ++count[tripletRow_[t] + 1];
      ++count[tripletCol_[t] + 1];
    }
  for (int i = 0; i < n; ++i) count[i + 1] += count[i];
  std::vector<int> idx(count[n]);
  std::vector<int> next(count.begin(), count.end() - 1);
  for (int t = 0; t < nnz; ++t) {
    const int r = tripletRow_[t], c = tripletCol_[t];
    if (r == c) continue;
    idx[next[r]++] = c;
    idx[next[c]++] = r;
  }
  adjPtr_.assign(n + 1, 0);
  adjIdx_.clear();
  adjIdx_.reserve(idx.size());
  for (int i = 0; i < n; ++i) {
    std::sort(idx.begin() + count[i], idx.begin() + count[i + 1]);
    const auto end = std::unique(idx.begin() + count[i], idx.begin() + count[i + 1]);
    adjIdx_.insert(adjIdx_.end(), idx.begin() + count[i], end);
    adjPtr_[i + 1] = static_cast<int>(adjIdx_.size());
  }
  ordered_ = false;
  factorized_ = false;
  negative_ = 0;
}

void SparseLdl::order(const double* values) {
  const int n = n_;
  // approximate minimum degree on the pattern, given as its lower triangle with the diagonal
  // (Eigen's AMD needs the diagonal present), mapped without copying
  std::vector<int> outer(n + 1, 0), inner;
  inner.reserve(adjIdx_.size() / 2 + n);
  for (int i = 0; i < n; ++i) {
    inner.push_back(i);
    for (int p = adjPtr_[i]; p < adjPtr_[i + 1]; ++p)
      if (adjIdx_[p] > i) inner.push_back(adjIdx_[p]);
    outer[i + 1] = static_cast<int>(inner.size());
  }
  const std::vector<double> ones(inner.size(), 1.0);
  const Eigen::Map<const Eigen::SparseMatrix<double, Eigen::ColMajor, int>> lower(
      n, n, static_cast<int>(inner.size()), outer.data(), inner.data(), ones.data());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> amd;
  Eigen::AMDOrdering<int>()(lower.selfadjointView<Eigen::Lower>(),
                            amd);  // amd.indices()[k]: the row eliminated k-th

  // Rows with a zero diagonal in this (first) matrix, the constraint rows of a KKT matrix, are
  // delayed: such a row is eliminated only after every neighbour with a non-zero diagonal (its
  // variables), except dense ones (a free duration couples to every constraint; AMD orders it
  // last), and after at least one neighbour of any kind. Then a leading block holds whole
  // constraint rows over their local variables: with a positive definite (1,1) block and local
  // Jacobian rows of full rank every leading block is non-singular, and every pivot has the sign
  // of its kind (Sylvester). Matching each constraint to one variable is not enough: two muscles
  // acting on the same joint give proportional rows.
  std::vector<double> diagonal(n, 0.0);
  for (int t = 0; t < nnz_; ++t)
    if (tripletRow_[t] == tripletCol_[t]) diagonal[tripletRow_[t]] += values[t];
  const int denseDegree = std::max(16, static_cast<int>(10.0 * std::sqrt(static_cast<double>(n))));
  auto isVariable = [&](int j) {
    return diagonal[j] != 0.0 && adjPtr_[j + 1] - adjPtr_[j] <= denseDegree;
  };
  std::vector<int> pending(n, 0);  // of a delayed row: its variables not yet eliminated
  std::vector<char> done(n, 0), waiting(n, 0), touched(n, 0);
  for (int i = 0; i < n; ++i)
    if (diagonal[i] == 0.0)
      for (int p = adjPtr_[i]; p < adjPtr_[i + 1]; ++p) pending[i] += isVariable(adjIdx_[p]);
  perm_.clear();
  perm_.reserve(n);
  std::vector<int> stack;
  auto ready = [&](int i) { return diagonal[i] != 0.0 || (pending[i] == 0 && touched[i]); };
  auto place = [&](int start) {
    stack.push_back(start);
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      perm_.push_back(i);
      done[i] = 1;
      const bool variable = isVariable(i);
      for (int p = adjPtr_[i]; p < adjPtr_[i + 1]; ++p) {
        const int j = adjIdx_[p];
        if (done[j] || diagonal[j] != 0.0) continue;
        touched[j] = 1;
        if (variable) --pending[j];
        if (waiting[j] && ready(j)) {
          waiting[j] = 0;
          stack.push_back(j);
        }
      }
    }
  };
  for (int k = 0; k < n; ++k) {
    const int i = amd.indices()[k];
    if (done[i] || waiting[i]) continue;
    if (ready(i))
      place(i);
    else
      waiting[i] = 1;
  }
  for (int i = 0; i < n; ++i)  // rows still waiting (singular if really zero)
    if (waiting[i]) {
      waiting[i] = 0;
      place(i);
    }
  iperm_.resize(n);
  for (int k = 0; k < n; ++k) iperm_[perm_[k]] = k;
  symbolic();
  ordered_ = true;
}

void SparseLdl::bucketTriplets(bool byLarger, std::vector<int>& ptr,
                               std::vector<int>& triplets) const {
  auto column = [&](int t) {
    const int a = tripletRowP_[t], b = tripletColP_[t];
    return byLarger ? std::max(a, b) : std::min(a, b);
  };
  ptr.assign(n_ + 1, 0);
  for (int t = 0; t < nnz_; ++t) ++ptr[column(t) + 1];
  for (int k = 0; k < n_; ++k) ptr[k + 1] += ptr[k];
  std::vector<int> next(ptr.begin(), ptr.end() - 1);
  triplets.resize(nnz_);
  for (int t = 0; t < nnz_; ++t) triplets[next[column(t)]++] = t;
}

void SparseLdl::symbolic() {
  const int n = n_;
  // the permuted row and column of every triplet
  tripletRowP_.resize(nnz_);
  tripletColP_.resize(nnz_);
  for (int t = 0; t < nnz_; ++t) {
    tripletRowP_[t] = iperm_[tripletRow_[t]];
    tripletColP_[t] = iperm_[tripletCol_[t]];
  }
  // upper triangle of P A Pᵀ by column (the column is the larger index): the rows
  std::vector<int> byColumn;
  bucketTriplets(true, colPtr_, byColumn);
  colRow_.resize(nnz_);
  for (int e = 0; e < nnz_; ++e)
    colRow_[e] = std::min(tripletRowP_[byColumn[e]], tripletColP_[byColumn[e]]);
  // elimination tree and column counts of L
  parent_.assign(n, -1);
  lnz_.assign(n, 0);
  flag_.assign(n, -1);
  for (int k = 0; k < n; ++k) {
    flag_[k] = k;
    for (int e = colPtr_[k]; e < colPtr_[k + 1]; ++e) {
      for (int i = colRow_[e]; flag_[i] != k; i = parent_[i]) {
        if (parent_[i] == -1) parent_[i] = k;
        ++lnz_[i];
        flag_[i] = k;
      }
    }
  }
  lp_.assign(n + 1, 0);
  for (int k = 0; k < n; ++k) lp_[k + 1] = lp_[k] + lnz_[k];
  // Rows of every column of L (ascending), from the elimination-tree reach of each row.
  li_.resize(lp_[n]);
  std::vector<int> next(lp_.begin(), lp_.end() - 1);
  std::fill(flag_.begin(), flag_.end(), -1);
  for (int k = 0; k < n; ++k) {
    flag_[k] = k;
    for (int e = colPtr_[k]; e < colPtr_[k + 1]; ++e)
      for (int i = colRow_[e]; flag_[i] != k; i = parent_[i]) {
        li_[next[i]++] = k;
        flag_[i] = k;
      }
  }
  // Fundamental supernodes: column j + 1 joins column j when it is j's parent and j's rows are
  // j + 1 and the rows of j + 1. Each supernode is stored as a dense column-major panel over its
  // rows: its own columns first, then the rows below, ascending.
  snStart_.clear();
  colSn_.assign(n, 0);
  for (int j = 0; j < n; ++j) {
    const bool joins = j > 0 && parent_[j - 1] == j && lnz_[j - 1] == lnz_[j] + 1;
    if (!joins) snStart_.push_back(j);
    colSn_[j] = static_cast<int>(snStart_.size()) - 1;
  }
  const int ns = static_cast<int>(snStart_.size());
  snStart_.push_back(n);
  snRowPtr_.assign(ns + 1, 0);
  snPanelPtr_.assign(ns + 1, 0);
  snRows_.clear();
  for (int sn = 0; sn < ns; ++sn) {
    const int f = snStart_[sn], l = snStart_[sn + 1] - 1, w = l - f + 1;
    for (int j = f; j <= l; ++j) snRows_.push_back(j);
    snRows_.insert(snRows_.end(), li_.begin() + lp_[l], li_.begin() + lp_[l + 1]);
    snRowPtr_[sn + 1] = static_cast<int>(snRows_.size());
    const long nr = snRowPtr_[sn + 1] - snRowPtr_[sn];
    snPanelPtr_[sn + 1] = snPanelPtr_[sn] + nr * w;
  }
  panel_.assign(snPanelPtr_[ns], 0.0);
  // updates: descendant d's rows [first, last) fall in target supernode s's columns
  std::vector<std::vector<std::array<int, 3>>> updates(ns);
  for (int d = 0; d < ns; ++d) {
    const int w = snStart_[d + 1] - snStart_[d];
    const int begin = snRowPtr_[d], end = snRowPtr_[d + 1];
    for (int p = begin + w; p < end;) {
      const int target = colSn_[snRows_[p]];
      int q = p;
      while (q < end && colSn_[snRows_[q]] == target) ++q;
      updates[target].push_back({d, p - begin, q - begin});
      p = q;
    }
  }
  updPtr_.assign(ns + 1, 0);
  upd_.clear();
  for (int sn = 0; sn < ns; ++sn) {
    upd_.insert(upd_.end(), updates[sn].begin(), updates[sn].end());
    updPtr_[sn + 1] = static_cast<int>(upd_.size());
  }
  rowMax_.assign(n, 0.0);
  // lower triangle of P A Pᵀ by column (the column is the smaller index), as (place in panel_,
  // triplet) pairs; and the place in the target's panel of each row an update brings
  bucketTriplets(false, lowPtr_, lowTriplet_);
  lowDest_.resize(nnz_);
  updRelPtr_.assign(upd_.size() + 1, 0);
  updRel_.clear();
  std::vector<int> rowPos(n, 0);
  int maxRows = 1, maxWidth = 1;
  for (int sn = 0; sn < ns; ++sn) {
    const int f = snStart_[sn], w = snStart_[sn + 1] - f;
    const int nr = snRowPtr_[sn + 1] - snRowPtr_[sn];
    maxRows = std::max(maxRows, nr);
    maxWidth = std::max(maxWidth, w);
    for (int i = 0; i < nr; ++i) rowPos[snRows_[snRowPtr_[sn] + i]] = i;
    for (int e = lowPtr_[f]; e < lowPtr_[f + w]; ++e) {
      const int t = lowTriplet_[e];
      const int a = tripletRowP_[t], b = tripletColP_[t];
      lowDest_[e] =
          snPanelPtr_[sn] + static_cast<long>(std::min(a, b) - f) * nr + rowPos[std::max(a, b)];
    }
    for (int u = updPtr_[sn]; u < updPtr_[sn + 1]; ++u) {
      const int d = upd_[u][0], first = upd_[u][1];
      for (int p = snRowPtr_[d] + first; p < snRowPtr_[d + 1]; ++p)
        updRel_.push_back(rowPos[snRows_[p]]);
      updRelPtr_[u + 1] = static_cast<int>(updRel_.size());
    }
  }
  update_.assign(2 * static_cast<size_t>(maxRows), 0.0);
  scale_.assign(2 * static_cast<size_t>(maxWidth), 0.0);
  d_.resize(n);
  work_.assign(n, 0.0);
}

COLLOCO_WIDE_CLONES SparseLdl::Status SparseLdl::factorize(const double* values) {
  if (!ordered_) order(values);
  const int ns = static_cast<int>(snStart_.size()) - 1;
  negative_ = 0;
  factorized_ = false;
  std::fill(rowMax_.begin(), rowMax_.end(), 0.0);
  double* const panel = panel_.data();
  double* const scale = scale_.data();
  double* const tmp = update_.data();
  for (int sn = 0; sn < ns; ++sn) {
    const int f = snStart_[sn], w = snStart_[sn + 1] - f;
    const int nr = snRowPtr_[sn + 1] - snRowPtr_[sn];
    double* P = panel + snPanelPtr_[sn];
    std::fill(P, P + static_cast<long>(nr) * w, 0.0);
    // this supernode's columns of A (lower triangle), and the largest entry of each row of
    // P A Pᵀ, the reference of the tiny-pivot test: every entry of a row k is in column k or
    // in a column before it, so the row's maximum is complete when column k is factorized
    for (int e = lowPtr_[f]; e < lowPtr_[f + w]; ++e) {
      const int t = lowTriplet_[e];
      const double v = values[t], a = std::abs(v);
      panel[lowDest_[e]] += v;
      double& r = rowMax_[tripletRowP_[t]];
      double& c = rowMax_[tripletColP_[t]];
      r = std::max(r, a);
      c = std::max(c, a);
    }
    // updates from descendants d: column c of the target loses L_d(first:, :) D_d L_d(c, :)ᵀ
    for (int u = updPtr_[sn]; u < updPtr_[sn + 1]; ++u) {
      const int d = upd_[u][0], first = upd_[u][1], last = upd_[u][2];
      const int fd = snStart_[d], wd = snStart_[d + 1] - fd;
      const int nrd = snRowPtr_[d + 1] - snRowPtr_[d];
      const double* Ld = panel + snPanelPtr_[d] + first;
      const int* rel = updRel_.data() + updRelPtr_[u];
      const int m1 = nrd - first, m2 = last - first;
      if (wd <= 2) {
        // a narrow descendant (one or two columns, as the variables of a diagonal (1,1) block
        // give): each target entry gets its one or two products directly
        const double* L0 = Ld;
        const double* L1 = Ld + nrd;
        const double d0 = d_[fd], d1 = wd == 2 ? d_[fd + 1] : 0.0;
        for (int c = 0; c < m2; ++c) {
          const double s0 = d0 * L0[c], s1 = wd == 2 ? d1 * L1[c] : 0.0;
          if (s0 == 0.0 && s1 == 0.0) continue;
          double* pc = P + static_cast<long>(rel[c]) * nr;
          if (wd == 2)
            for (int r = c; r < m1; ++r) pc[rel[r]] -= L0[r] * s0 + L1[r] * s1;
          else
            for (int r = c; r < m1; ++r) pc[rel[r]] -= L0[r] * s0;
        }
        continue;
      }
      // two target columns c, c + 1 at a time (rows from c + 1 shared), then a last single one
      double* scale1 = scale + wd;
      double* tmp1 = tmp + m1;
      int c = 0;
      for (; c + 2 <= m2; c += 2) {
        for (int j = 0; j < wd; ++j) {
          const double dj = d_[fd + j];
          const double* lj = Ld + static_cast<long>(j) * nrd;
          scale[j] = dj * lj[c];
          scale1[j] = dj * lj[c + 1];
        }
        std::fill(tmp + c, tmp + m1, 0.0);
        std::fill(tmp1 + c + 1, tmp1 + m1, 0.0);
        subtractColumns(Ld, nrd, wd, scale, c, c + 1, tmp);
        subtractColumns2(Ld, nrd, wd, scale, scale1, c + 1, m1, tmp, tmp1);
        double* pc = P + static_cast<long>(rel[c]) * nr;
        double* pc1 = P + static_cast<long>(rel[c + 1]) * nr;
        pc[rel[c]] += tmp[c];
        for (int r = c + 1; r < m1; ++r) {
          pc[rel[r]] += tmp[r];
          pc1[rel[r]] += tmp1[r];
        }
      }
      for (; c < m2; ++c) {
        for (int j = 0; j < wd; ++j) scale[j] = d_[fd + j] * Ld[static_cast<long>(j) * nrd + c];
        std::fill(tmp + c, tmp + m1, 0.0);
        subtractColumns(Ld, nrd, wd, scale, c, m1, tmp);
        double* pc = P + static_cast<long>(rel[c]) * nr;
        for (int r = c; r < m1; ++r) pc[rel[r]] += tmp[r];
      }
    }
    // dense LDLᵀ of the panel, left-looking (no pivoting), two columns k, k + 1 at a time: both
    // receive the columns before k together, then k + 1 receives k
    auto finish = [&](int k) {
      double* ck = P + static_cast<long>(k) * nr;
      const double dk = ck[k];
      if (!(std::abs(dk) > pivotTolerance_ * rowMax_[f + k])) return false;  // also NaN
      d_[f + k] = dk;
      if (dk < 0.0) ++negative_;
      const double inv = 1.0 / dk;
      for (int r = k + 1; r < nr; ++r) ck[r] *= inv;
      return true;
    };
    double* scale1 = scale + w;
    int k = 0;
    for (; k + 2 <= w; k += 2) {
      double* ck = P + static_cast<long>(k) * nr;
      double* ck1 = ck + nr;
      for (int j = 0; j < k; ++j) {
        const double* pj = P + static_cast<long>(j) * nr;
        scale[j] = d_[f + j] * pj[k];
        scale1[j] = d_[f + j] * pj[k + 1];
      }
      subtractColumns(P, nr, k, scale, k, k + 1, ck);
      subtractColumns2(P, nr, k, scale, scale1, k + 1, nr, ck, ck1);
      if (!finish(k)) return Status::Singular;
      const double t = d_[f + k] * ck[k + 1];
      for (int r = k + 1; r < nr; ++r) ck1[r] -= ck[r] * t;
      if (!finish(k + 1)) return Status::Singular;
    }
    for (; k < w; ++k) {
      double* ck = P + static_cast<long>(k) * nr;
      for (int j = 0; j < k; ++j) scale[j] = d_[f + j] * P[static_cast<long>(j) * nr + k];
      subtractColumns(P, nr, k, scale, k, nr, ck);
      if (!finish(k)) return Status::Singular;
    }
  }
  factorized_ = true;
  return Status::Ok;
}

void SparseLdl::solve(double* rhs) const {
  const int n = n_;
  const int ns = static_cast<int>(snStart_.size()) - 1;
  double* x = work_.data();
  for (int k = 0; k < n; ++k) x[k] = rhs[perm_[k]];
  for (int sn = 0; sn < ns; ++sn) {
    const int f = snStart_[sn], w = snStart_[sn + 1] - f;
    const int* rows = snRows_.data() + snRowPtr_[sn];
    const int nr = snRowPtr_[sn + 1] - snRowPtr_[sn];
    const double* P = panel_.data() + snPanelPtr_[sn];
    for (int j = 0; j < w; ++j) {
      const double xj = x[f + j];
      const double* cj = P + static_cast<long>(j) * nr;
      for (int r = j + 1; r < nr; ++r) x[rows[r]] -= cj[r] * xj;
    }
  }
  for (int k = 0; k < n; ++k) x[k] /= d_[k];
  for (int sn = ns - 1; sn >= 0; --sn) {
    const int f = snStart_[sn], w = snStart_[sn + 1] - f;
    const int* rows = snRows_.data() + snRowPtr_[sn];
    const int nr = snRowPtr_[sn + 1] - snRowPtr_[sn];
    const double* P = panel_.data() + snPanelPtr_[sn];
    for (int j = w - 1; j >= 0; --j) {
      const double* cj = P + static_cast<long>(j) * nr;
      double s = x[f + j];
      for (int r = j + 1; r < nr; ++r) s -= cj[r] * x[rows[r]];
      x[f + j] = s;
    }
  }
  for (int k = 0; k < n; ++k) {
    rhs[perm_[k]] = x[k];
    x[k] = 0.0;
  }
}

}  // namespace colloco
