// MA27's calling convention around colloco::SparseLdl (see ipopt_linear_solver.hpp).
#include "ipopt_linear_solver.hpp"

extern "C" {
#include <HSLLoader.h>
}

#include <atomic>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "colloco/nlp/sparse_ldl.hpp"

namespace colloco::detail {
namespace {

// MA27's error flags as Ipopt reads them: INFO(1) = 0 success, 3 singular, < 0 error.
constexpr ipfint kSuccess = 0, kSingular = 3, kError = -1;

struct Registry {
  int depth = 0;
  struct Slot {
    int serial = 0;
    std::unique_ptr<SparseLdl> ldl;
  };
  std::vector<Slot> slots;
};

thread_local Registry registry;
std::atomic<int> nextSerial{1};

// The factor whose handle MA27AD wrote into ikeep, or nullptr.
SparseLdl* lookup(const ipfint* ikeep, ipfint n) {
  const int slot = ikeep[0], serial = ikeep[1];
  if (slot < 0 || slot >= static_cast<int>(registry.slots.size())) return nullptr;
  Registry::Slot& s = registry.slots[slot];
  if (s.serial != serial || !s.ldl || s.ldl->dimension() != n) return nullptr;
  return s.ldl.get();
}

// MA27ID: defaults. CNTL(1) is the pivot tolerance Ipopt overwrites with ma27_pivtol.
void ma27id(ipfint* icntl, double* cntl) {
  for (int i = 0; i < 30; ++i) icntl[i] = 0;
  for (int i = 0; i < 5; ++i) cntl[i] = 0.0;
  cntl[0] = 1e-8;
}

// MA27AD: analysis. Creates the factor object and stores its handle in IKEEP(1..3).
void ma27ad(ipfint* n, ipfint* nz, const ipfint* irn, const ipfint* icn, ipfint* /*iw*/,
            ipfint* /*liw*/, ipfint* ikeep, ipfint* /*iw1*/, ipfint* nsteps, ipfint* /*iflag*/,
            ipfint* /*icntl*/, double* /*cntl*/, ipfint* info, double* ops) {
  for (int i = 0; i < 20; ++i) info[i] = 0;
  *ops = 0.0;
  *nsteps = 1;
  if (registry.depth == 0 || *n < 1) {  // only inside a NativeLinearSolverScope
    info[0] = kError;
    return;
  }
  auto ldl = std::make_unique<SparseLdl>();
  try {
    ldl->analyze(*n, *nz, irn, icn, 1);
  } catch (const std::exception&) {
    info[0] = kError;
    return;
  }
  const int serial = nextSerial.fetch_add(1) & 0x3fffffff;
  registry.slots.push_back({serial, std::move(ldl)});
  ikeep[0] = static_cast<ipfint>(registry.slots.size() - 1);
  ikeep[1] = serial;
  ikeep[2] = *n;
  info[4] = *nz;  // real workspace: only the values Ipopt passes in A
  info[5] = 3;    // integer workspace: the handle, copied into IW for MA27CD
}

// MA27BD: factorization of the values in A (first NZ entries). INFO(15): negative eigenvalues.
void ma27bd(ipfint* n, ipfint* /*nz*/, const ipfint* /*irn*/, const ipfint* /*icn*/, double* a,
            ipfint* /*la*/, ipfint* iw, ipfint* liw, ipfint* ikeep, ipfint* nsteps, ipfint* maxfrt,
            ipfint* /*iw1*/, ipfint* /*icntl*/, double* cntl, ipfint* info) {
  for (int i = 0; i < 20; ++i) info[i] = 0;
  *nsteps = 1;
  *maxfrt = 1;
  SparseLdl* ldl = lookup(ikeep, *n);
  if (ldl == nullptr || *liw < 3) {
    info[0] = kError;
    return;
  }
  // MA27CD receives IW but not IKEEP: hand the handle on through IW
  for (int i = 0; i < 3; ++i) iw[i] = ikeep[i];
  // Ipopt's ma27_pivtol (1e-8 by default, raised towards ma27_pivtolmax when a solve is
  // inaccurate) scales our tiny-pivot threshold, 1e-14 × the row's largest entry by default.
  ldl->setPivotTolerance(1e-6 * cntl[0]);
  const SparseLdl::Status status = ldl->factorize(a);
  info[0] = status == SparseLdl::Status::Ok ? kSuccess : kSingular;
  info[14] = ldl->negativeEigenvalues();
}

// MA27CD: solve with the factor, in place in RHS. MA27CD has no error flag: without a valid
// factor the solution is NaN, which Ipopt rejects.
void ma27cd(ipfint* n, double* /*a*/, ipfint* /*la*/, ipfint* iw, ipfint* liw, double* /*w*/,
            ipfint* /*maxfrt*/, double* rhs, ipfint* /*iw1*/, ipfint* /*nsteps*/, ipfint* /*icntl*/,
            double* /*cntl*/) {
  SparseLdl* ldl = *liw >= 3 ? lookup(iw, *n) : nullptr;
  if (ldl == nullptr || !ldl->factorized()) {
    for (int i = 0; i < *n; ++i) rhs[i] = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  ldl->solve(rhs);
}

}  // namespace

NativeLinearSolverScope::NativeLinearSolverScope() {
  static std::once_flag installed;
  std::call_once(installed, [] { LSL_setMA27(ma27ad, ma27bd, ma27cd, ma27id); });
  ++registry.depth;
}

NativeLinearSolverScope::~NativeLinearSolverScope() {
  if (--registry.depth == 0) registry.slots.clear();
}

}  // namespace colloco::detail
