// Sparse LDLᵀ with a static, fixed-up AMD order (see sparse_ldl.hpp).
#include "colloco/nlp/sparse_ldl.hpp"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace colloco {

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

void SparseLdl::symbolic() {
  const int n = n_;
  // upper triangle of P A Pᵀ by column, pointing back to the triplets
  colPtr_.assign(n + 1, 0);
  for (int t = 0; t < nnz_; ++t)
    ++colPtr_[std::max(iperm_[tripletRow_[t]], iperm_[tripletCol_[t]]) + 1];
  for (int k = 0; k < n; ++k) colPtr_[k + 1] += colPtr_[k];
  colRow_.resize(nnz_);
  colTriplet_.resize(nnz_);
  std::vector<int> next(colPtr_.begin(), colPtr_.end() - 1);
  for (int t = 0; t < nnz_; ++t) {
    const int a = iperm_[tripletRow_[t]], b = iperm_[tripletCol_[t]];
    const int e = next[std::max(a, b)]++;
    colRow_[e] = std::min(a, b);
    colTriplet_[e] = t;
  }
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
  next.assign(lp_.begin(), lp_.end() - 1);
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
  long maxUpdate = 0;
  for (int d = 0; d < ns; ++d) {
    const int w = snStart_[d + 1] - snStart_[d];
    const int begin = snRowPtr_[d], end = snRowPtr_[d + 1];
    for (int p = begin + w; p < end;) {
      const int target = colSn_[snRows_[p]];
      int q = p;
      while (q < end && colSn_[snRows_[q]] == target) ++q;
      updates[target].push_back({d, p - begin, q - begin});
      maxUpdate = std::max(maxUpdate, static_cast<long>(end - p) * (q - p));
      p = q;
    }
  }
  updPtr_.assign(ns + 1, 0);
  upd_.clear();
  for (int sn = 0; sn < ns; ++sn) {
    upd_.insert(upd_.end(), updates[sn].begin(), updates[sn].end());
    updPtr_[sn + 1] = static_cast<int>(upd_.size());
  }
  update_.assign(maxUpdate, 0.0);
  rowMax_.assign(n, 0.0);
  // lower triangle of P A Pᵀ by column (rows >= the column), pointing back to the triplets
  lowPtr_.assign(n + 1, 0);
  for (int t = 0; t < nnz_; ++t)
    ++lowPtr_[std::min(iperm_[tripletRow_[t]], iperm_[tripletCol_[t]]) + 1];
  for (int k = 0; k < n; ++k) lowPtr_[k + 1] += lowPtr_[k];
  lowRow_.resize(nnz_);
  lowTriplet_.resize(nnz_);
  next.assign(lowPtr_.begin(), lowPtr_.end() - 1);
  for (int t = 0; t < nnz_; ++t) {
    const int a = iperm_[tripletRow_[t]], b = iperm_[tripletCol_[t]];
    const int e = next[std::min(a, b)]++;
    lowRow_[e] = std::max(a, b);
    lowTriplet_[e] = t;
  }
  rowPos_.assign(n, 0);
  d_.resize(n);
  work_.assign(n, 0.0);
}

SparseLdl::Status SparseLdl::factorize(const double* values) {
  if (!ordered_) order(values);
  const int ns = static_cast<int>(snStart_.size()) - 1;
  negative_ = 0;
  factorized_ = false;
  // the largest entry of each row of P A Pᵀ: the reference of the tiny-pivot test
  std::fill(rowMax_.begin(), rowMax_.end(), 0.0);
  for (int t = 0; t < nnz_; ++t) {
    const double a = std::abs(values[t]);
    double& r = rowMax_[iperm_[tripletRow_[t]]];
    double& c = rowMax_[iperm_[tripletCol_[t]]];
    r = std::max(r, a);
    c = std::max(c, a);
  }
  for (int sn = 0; sn < ns; ++sn) {
    const int f = snStart_[sn], w = snStart_[sn + 1] - f;
    const int* rows = snRows_.data() + snRowPtr_[sn];
    const int nr = snRowPtr_[sn + 1] - snRowPtr_[sn];
    double* P = panel_.data() + snPanelPtr_[sn];
    for (int i = 0; i < nr; ++i) rowPos_[rows[i]] = i;
    std::fill(P, P + static_cast<long>(nr) * w, 0.0);
    // this supernode's columns of A (lower triangle)
    for (int j = 0; j < w; ++j)
      for (int e = lowPtr_[f + j]; e < lowPtr_[f + j + 1]; ++e)
        P[static_cast<long>(j) * nr + rowPos_[lowRow_[e]]] += values[lowTriplet_[e]];
    // updates from descendants: T = L_d(first:, :) D_d L_d(first:last, :)ᵀ, then scattered
    for (int u = updPtr_[sn]; u < updPtr_[sn + 1]; ++u) {
      const int d = upd_[u][0], first = upd_[u][1], last = upd_[u][2];
      const int fd = snStart_[d], wd = snStart_[d + 1] - fd;
      const int* rd = snRows_.data() + snRowPtr_[d];
      const int nrd = snRowPtr_[d + 1] - snRowPtr_[d];
      const double* Ld = panel_.data() + snPanelPtr_[d];
      const int m1 = nrd - first, m2 = last - first;
      double* T = update_.data();
      std::fill(T, T + static_cast<long>(m1) * m2, 0.0);
      for (int j = 0; j < wd; ++j) {
        const double* col = Ld + static_cast<long>(j) * nrd + first;
        const double dj = d_[fd + j];
        for (int c = 0; c < m2; ++c) {
          const double t = dj * col[c];
          if (t == 0.0) continue;
          double* tc = T + static_cast<long>(c) * m1;
          for (int r = c; r < m1; ++r) tc[r] += col[r] * t;
        }
      }
      for (int c = 0; c < m2; ++c) {
        double* pc = P + static_cast<long>(rd[first + c] - f) * nr;
        const double* tc = T + static_cast<long>(c) * m1;
        for (int r = c; r < m1; ++r) pc[rowPos_[rd[first + r]]] -= tc[r];
      }
    }
    // dense LDLᵀ of the panel, column by column (no pivoting)
    for (int j = 0; j < w; ++j) {
      double* cj = P + static_cast<long>(j) * nr;
      const double dj = cj[j];
      if (!(std::abs(dj) > pivotTolerance_ * rowMax_[f + j])) return Status::Singular;  // also NaN
      d_[f + j] = dj;
      if (dj < 0.0) ++negative_;
      for (int k = j + 1; k < w; ++k) {
        const double t = cj[k] / dj;
        if (t == 0.0) continue;
        double* ck = P + static_cast<long>(k) * nr;
        for (int r = k; r < nr; ++r) ck[r] -= cj[r] * t;
      }
      const double inv = 1.0 / dj;
      for (int r = j + 1; r < nr; ++r) cj[r] *= inv;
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
