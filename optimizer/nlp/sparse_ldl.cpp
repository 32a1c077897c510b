// Sparse LDLᵀ with a static, fixed-up AMD order (see sparse_ldl.hpp).
#include "colloco/nlp/sparse_ldl.hpp"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>

#include <algorithm>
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
  // approximate minimum degree on the pattern (Eigen's AMD needs the diagonal present)
  std::vector<Eigen::Triplet<double, int>> entries;
  entries.reserve(adjIdx_.size() + n);
  for (int i = 0; i < n; ++i) {
    entries.emplace_back(i, i, 1.0);
    for (int p = adjPtr_[i]; p < adjPtr_[i + 1]; ++p) entries.emplace_back(adjIdx_[p], i, 1.0);
  }
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> pattern(n, n);
  pattern.setFromTriplets(entries.begin(), entries.end());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> amd;
  Eigen::AMDOrdering<int>()(pattern, amd);  // amd.indices()[k]: the row eliminated k-th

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
  // The pattern is static: row k of L (its columns in a topological order of the elimination
  // tree, from the reach of column k of A) and so the rows of every column of L, in order.
  li_.resize(lp_[n]);
  lx_.resize(lp_[n]);
  rowPtr_.assign(n + 1, 0);
  rowIdx_.resize(lp_[n]);
  pattern_.resize(n);
  next.assign(lp_.begin(), lp_.end() - 1);
  std::fill(flag_.begin(), flag_.end(), -1);
  int count = 0;
  for (int k = 0; k < n; ++k) {
    int top = n;
    flag_[k] = k;
    for (int e = colPtr_[k]; e < colPtr_[k + 1]; ++e) {
      int len = 0;
      for (int i = colRow_[e]; flag_[i] != k; i = parent_[i]) {
        pattern_[len++] = i;
        flag_[i] = k;
      }
      while (len > 0) pattern_[--top] = pattern_[--len];
    }
    rowPtr_[k] = count;
    for (; top < n; ++top) {
      const int i = pattern_[top];
      rowIdx_[count++] = i;
      li_[next[i]++] = k;
    }
  }
  rowPtr_[n] = count;
  d_.resize(n);
  work_.assign(n, 0.0);
}

SparseLdl::Status SparseLdl::factorize(const double* values) {
  if (!ordered_) order(values);
  const int n = n_;
  double* y = work_.data();
  const int* li = li_.data();
  double* lx = lx_.data();
  int* filled = lnz_.data();  // entries of each column of L computed so far
  std::fill(lnz_.begin(), lnz_.end(), 0);
  negative_ = 0;
  factorized_ = false;
  for (int k = 0; k < n; ++k) {
    // scatter column k of the upper triangle of P A Pᵀ, noting its largest entry
    double colMax = 0.0;
    for (int e = colPtr_[k]; e < colPtr_[k + 1]; ++e) {
      const double a = values[colTriplet_[e]];
      y[colRow_[e]] += a;
      colMax = std::max(colMax, std::abs(a));
    }
    // row k of L: solve with the rows above, in the static topological order
    double d = y[k];
    y[k] = 0.0;
    for (int t = rowPtr_[k]; t < rowPtr_[k + 1]; ++t) {
      const int i = rowIdx_[t];
      const double yi = y[i];
      y[i] = 0.0;
      const int begin = lp_[i], end = begin + filled[i];
      for (int p = begin; p < end; ++p) y[li[p]] -= lx[p] * yi;
      const double lki = yi / d_[i];
      d -= lki * yi;
      lx[end] = lki;
      ++filled[i];
    }
    // (the work vector is clean here: row k touched only rows <= k, all reset above)
    if (!(std::abs(d) > pivotTolerance_ * colMax)) return Status::Singular;  // also NaN
    d_[k] = d;
    if (d < 0.0) ++negative_;
  }
  factorized_ = true;
  return Status::Ok;
}

void SparseLdl::solve(double* rhs) const {
  const int n = n_;
  double* x = work_.data();
  for (int k = 0; k < n; ++k) x[k] = rhs[perm_[k]];
  for (int j = 0; j < n; ++j) {
    const double xj = x[j];
    for (int p = lp_[j]; p < lp_[j + 1]; ++p) x[li_[p]] -= lx_[p] * xj;
  }
  for (int j = 0; j < n; ++j) x[j] /= d_[j];
  for (int j = n - 1; j >= 0; --j) {
    double s = x[j];
    for (int p = lp_[j]; p < lp_[j + 1]; ++p) s -= lx_[p] * x[li_[p]];
    x[j] = s;
  }
  for (int k = 0; k < n; ++k) {
    rhs[perm_[k]] = x[k];
    x[k] = 0.0;
  }
}

}  // namespace colloco
