// Cost of the forward-dynamics derivatives (∂q̈/∂q, ∂q̈/∂v, ∂q̈/∂τ) against one ABA call and
// against MuJoCo's finite-difference transition derivatives mjd_transitionFD on the same model.
//
// Models: a 12-joint fixed-base chain, an 18-dof floating quadruped-sized tree (trunk + 4 legs ×
// 3 joints) and a 30-body random tree. MuJoCo reads the MJCF exported from the native Model
// (exportMjcf: same bodies, inertias and coordinates; floating base as six joints), with
// contacts and constraints disabled and one motor per actuated joint, so that its B matrix is
// the counterpart of ∂q̈/∂τ. mjd_transitionFD differentiates one mj_step by forward differences
// (eps 1e-6), the cheapest setting. Our set is exact and includes ∂τ/∂q, ∂τ/∂v, M and M⁻¹.
//
// First a summary table (median of batches, µs per call), then the Google Benchmark runs.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "colloco/dynamics/aba.hpp"
#include "colloco/dynamics/derivatives.hpp"
#include "colloco/dynamics/rnea.hpp"
#include "colloco/model/synthetic.hpp"
#include "colloco/mujoco/handle.hpp"
#include "colloco/mujoco/mjcf.hpp"

#ifndef COLLOCO_BUILD_TYPE
#define COLLOCO_BUILD_TYPE ""
#endif

namespace colloco {
namespace {

struct BenchModel {
  std::string name;
  std::string urdf;
  bool floating;
};

std::vector<BenchModel> benchModels() {
  std::mt19937 rng(2024);
  std::vector<BenchModel> models;
  models.push_back({"chain12", randomChainUrdf(rng, 12), false});
  models.push_back({"quadruped18", quadrupedTreeUrdf(), true});
  RandomTreeOptions opt;
  opt.links = 30;
  opt.fixedFraction = 0.0;
  models.push_back({"random30", randomTreeUrdf(rng, opt, "random30"), false});
  return models;
}

// One model, its state and everything the timed calls need.
struct Fixture {
  explicit Fixture(const BenchModel& bm)
      : model(loadUrdfString(bm.urdf, {bm.floating}, bm.name)), data(model), ddata(model) {
    std::mt19937 rng(1);
    q = randomVector(rng, model.nv, -1, 1);
    v = randomVector(rng, model.nv, -1, 1);
    tau = randomVector(rng, model.nv, -1, 1);
    mj::MjcfOptions opt;
    opt.floor = false;
    opt.visualGeoms = false;
    opt.actuators = true;
    m = mj::loadXmlString(mj::exportMjcf(model, opt), bm.name + ".xml");
    m->opt.disableflags |= mjDSBL_CONTACT | mjDSBL_CONSTRAINT | mjDSBL_PASSIVE;
    d = mj::makeData(m.get());
    for (int i = 0; i < model.nv; ++i) {
      const int jnt = mj_name2id(m.get(), mjOBJ_JOINT, model.jointName[i].c_str());
      d->qpos[m->jnt_qposadr[jnt]] = q[i];
      d->qvel[m->jnt_dofadr[jnt]] = v[i];
    }
    for (int a = 0; a < m->nu; ++a) d->ctrl[a] = 0.1;
    // contacts: every link named *_foot (the quadruped's four feet)
    std::vector<int> feet;
    for (int k = 0; k < static_cast<int>(model.frames.size()); ++k) {
      const std::string& name = model.frames[k].name;
      if (name.size() > 5 && name.compare(name.size() - 5, 5, "_foot") == 0) feet.push_back(k);
    }
    if (!feet.empty()) {
      cdata = std::make_unique<ContactData>(model, feet);
      cddata = std::make_unique<ContactDerivativeData>(model, *cdata);
    }
    const int nx = 2 * m->nv + m->na;
    A.assign(static_cast<size_t>(nx) * nx, 0.0);
    B.assign(static_cast<size_t>(nx) * std::max(1, m->nu), 0.0);
  }

  void aba() { colloco::aba(model, data, q, v, tau); }
  void derivatives() { abaDerivatives(model, data, ddata, q, v, tau); }
  void rneaDerivatives() { colloco::rneaDerivatives(model, data, ddata, q, v, tau); }
  void contactDerivatives() {
    contactDynamicsDerivatives(model, data, *cdata, ddata, *cddata, q, v, tau);
  }
  void mujocoFD() {
    mjd_transitionFD(m.get(), d.get(), 1e-6, 0, A.data(), m->nu > 0 ? B.data() : nullptr, nullptr,
                     nullptr);
  }

  Model model;
  Data data;
  DerivativeData ddata;
  std::unique_ptr<ContactData> cdata;
  std::unique_ptr<ContactDerivativeData> cddata;
  VecX q, v, tau;
  mj::ModelPtr m;
  mj::DataPtr d;
  std::vector<mjtNum> A, B;
};

/// Thread CPU time in seconds: on a machine shared with other work, wall-clock time also counts
/// the time the thread waits for a core.
double cpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// Median over batches of the thread CPU time per call, in microseconds.
double microsecondsPerCall(const std::function<void()>& fn) {
  for (int i = 0; i < 200; ++i) fn();
  int batch = 1;
  for (;;) {
    const double t0 = cpuSeconds();
    for (int i = 0; i < batch; ++i) fn();
    if (cpuSeconds() - t0 > 2e-3 || batch > (1 << 24)) break;
    batch *= 2;
  }
  std::vector<double> samples;
  for (int b = 0; b < 31; ++b) {
    const double t0 = cpuSeconds();
    for (int i = 0; i < batch; ++i) fn();
    samples.push_back((cpuSeconds() - t0) * 1e6 / batch);
  }
  std::nth_element(samples.begin(), samples.begin() + samples.size() / 2, samples.end());
  return samples[samples.size() / 2];
}

void printSummary(const std::vector<BenchModel>& models) {
  std::printf("build type: %s\n", COLLOCO_BUILD_TYPE);
  std::printf("%-12s %4s %9s %11s %9s %12s %10s %12s\n", "model", "nv", "ABA[us]", "RNEAd[us]",
              "ABAd[us]", "ABAd/ABA", "mjdFD[us]", "mjdFD/ABAd");
  for (const auto& bm : models) {
    Fixture f(bm);
    const double aba = microsecondsPerCall([&] { f.aba(); });
    const double rneaD = microsecondsPerCall([&] { f.rneaDerivatives(); });
    const double abaD = microsecondsPerCall([&] { f.derivatives(); });
    const double fd = microsecondsPerCall([&] { f.mujocoFD(); });
    std::printf("%-12s %4d %9.3f %11.3f %9.3f %12.2f %10.2f %12.1f\n", bm.name.c_str(), f.model.nv,
                aba, rneaD, abaD, abaD / aba, fd, fd / abaD);
  }
  std::printf(
      "(thread CPU time per call, median of 31 batches; RNEAd = rneaDerivatives, ABAd = "
      "abaDerivatives: q̈ and ∂q̈/∂q, ∂q̈/∂v, ∂q̈/∂τ; mjdFD = mjd_transitionFD, forward "
      "differences)\n");
  for (const auto& bm : models) {
    Fixture f(bm);
    if (!f.cdata) continue;
    const double aba = microsecondsPerCall([&] { f.aba(); });
    const double cd = microsecondsPerCall([&] { f.contactDerivatives(); });
    std::printf("%s: contactDynamicsDerivatives with %d point contacts %.3f us (%.2f x ABA)\n",
                bm.name.c_str(), static_cast<int>(f.cdata->frames.size()), cd, cd / aba);
  }
  std::fflush(stdout);
}

void registerBenchmarks(const std::vector<BenchModel>& models) {
  for (const auto& bm : models) {
    auto fixture = std::make_shared<Fixture>(bm);
    benchmark::RegisterBenchmark(("ABA/" + bm.name).c_str(), [fixture](benchmark::State& state) {
      for (auto _ : state) fixture->aba();
    })->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("RneaDerivatives/" + bm.name).c_str(),
                                 [fixture](benchmark::State& state) {
                                   for (auto _ : state) fixture->rneaDerivatives();
                                 })
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("AbaDerivatives/" + bm.name).c_str(),
                                 [fixture](benchmark::State& state) {
                                   for (auto _ : state) fixture->derivatives();
                                 })
        ->Unit(benchmark::kMicrosecond);
    if (fixture->cdata) {
      benchmark::RegisterBenchmark(("ContactDerivatives/" + bm.name).c_str(),
                                   [fixture](benchmark::State& state) {
                                     for (auto _ : state) fixture->contactDerivatives();
                                   })
          ->Unit(benchmark::kMicrosecond);
    }
    benchmark::RegisterBenchmark(("MujocoTransitionFD/" + bm.name).c_str(),
                                 [fixture](benchmark::State& state) {
                                   for (auto _ : state) fixture->mujocoFD();
                                 })
        ->Unit(benchmark::kMicrosecond);
  }
}

}  // namespace
}  // namespace colloco

int main(int argc, char** argv) {
  const std::string buildType = COLLOCO_BUILD_TYPE;
  if (buildType == "Debug" || buildType.empty()) {
    std::fprintf(stderr,
                 "derivatives_bench: refusing to benchmark a %s build; configure with "
                 "-DCMAKE_BUILD_TYPE=Release\n",
                 buildType.empty() ? "build-type-less" : buildType.c_str());
    return 1;
  }
  colloco::mj::installErrorHandlers();
  const auto models = colloco::benchModels();
  colloco::printSummary(models);
  benchmark::Initialize(&argc, argv);
  colloco::registerBenchmarks(models);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
