// `colloco bench robustness --samples 4 --json`: the trot solved and swept on one thread and on
// every core, both sweeps timed. The test checks what the report holds (build type, samples,
// positive wall times and rates, their ratio, equal results), not how fast this machine is. A
// Debug build is refused, as by the other benchmarks.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/run_command.hpp"

namespace colloco {
namespace {

TEST(BenchRobustness, ReportsRatesOfOneThreadAndEveryCore) {
  const std::string buildType = COLLOCO_BUILD_TYPE;
  const auto r = test::runCommand(std::string("cd ") + COLLOCO_SOURCE_DIR + " && " +
                                  test::collocoBinary() + " bench robustness --samples 4 --json");
  if (buildType == "Debug" || buildType.empty()) {
    EXPECT_EQ(r.exitCode, 2) << r.out << r.err;
    EXPECT_NE(r.err.find("refusing to benchmark"), std::string::npos) << r.err;
    return;
  }
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["build_type"], buildType);
  EXPECT_EQ(j["scenario"], "scenarios/trot.yaml");
  EXPECT_EQ(j["samples"], 4);
  EXPECT_EQ(j["jobs"], 5);  // the unperturbed replay and the samples: no margins, no long horizon
  ASSERT_TRUE(j.contains("threads_1") && j.contains("threads_all")) << j.dump(2);
  EXPECT_EQ(j["threads_1"]["threads"], 1);
  EXPECT_GE(j["threads_all"]["threads"].get<int>(), 1);
  for (const char* k : {"threads_1", "threads_all"}) {
    const double wall = j[k]["wall_s"].get<double>();
    EXPECT_GT(wall, 0.0) << k;
    EXPECT_GT(j[k]["samples_per_s"].get<double>(), 0.0) << k;
    EXPECT_NEAR(j[k]["samples_per_s"].get<double>(), 4 / wall, 1e-9 * (4 / wall)) << k;
  }
  EXPECT_GT(j["speedup"].get<double>(), 0.0);
  EXPECT_NEAR(j["speedup"].get<double>(),
              j["threads_1"]["wall_s"].get<double>() / j["threads_all"]["wall_s"].get<double>(),
              1e-9 * j["speedup"].get<double>());
  EXPECT_EQ(j["results_identical"], true);
  EXPECT_GE(j["pass_rate"].get<double>(), 0.0);
  EXPECT_LE(j["pass_rate"].get<double>(), 1.0);
}

// `colloco bench dynamics --json`: per benchmark model, colloco's ABA, RNEA, CRBA, derivatives
// and weighted forward-dynamics Hessian (floating models: also the point- and flat-contact
// dynamics' derivatives and weighted Hessians), and MuJoCo's forward pass, mass matrix and inverse
// dynamics, and Bullet's inverse dynamics and mass matrix, on the same model, each a positive time,
// with the ratios the report states, and Bullet's results equal to colloco's at the benchmark's
// state (round-off apart).
TEST(BenchDynamics, ReportsEngineMujocoAndBulletTimes) {
  const std::string buildType = COLLOCO_BUILD_TYPE;
  const auto r = test::runCommand(test::collocoBinary() + " bench dynamics --json");
  if (buildType == "Debug" || buildType.empty()) {
    EXPECT_EQ(r.exitCode, 2) << r.out << r.err;
    return;
  }
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["build_type"], buildType);
  ASSERT_EQ(j["models"].size(), 4u);
  int floating = 0;
  for (const auto& m : j["models"]) {
    for (const char* k : {"aba_us", "rnea_us", "crba_us", "aba_derivatives_us", "mujoco_forward_us",
                          "mujoco_crb_us", "mujoco_crb_only_us", "mujoco_rne_us",
                          "bullet_inverse_dynamics_us", "bullet_mass_matrix_us"})
      EXPECT_GT(m[k].get<double>(), 0.0) << m["model"] << " " << k;
    EXPECT_NEAR(m["mujoco_crb_over_crba"].get<double>(),
                m["mujoco_crb_us"].get<double>() / m["crba_us"].get<double>(), 1e-9);
    EXPECT_NEAR(m["mujoco_rne_over_rnea"].get<double>(),
                m["mujoco_rne_us"].get<double>() / m["rnea_us"].get<double>(), 1e-9);
    EXPECT_NEAR(m["bullet_inverse_dynamics_over_rnea"].get<double>(),
                m["bullet_inverse_dynamics_us"].get<double>() / m["rnea_us"].get<double>(), 1e-9);
    EXPECT_NEAR(m["bullet_mass_matrix_over_crba"].get<double>(),
                m["bullet_mass_matrix_us"].get<double>() / m["crba_us"].get<double>(), 1e-9);
    EXPECT_GE(m["bullet_max_relative_difference"].get<double>(), 0.0) << m["model"];
    EXPECT_LT(m["bullet_max_relative_difference"].get<double>(), 1e-10) << m["model"];
    EXPECT_GT(m["second_derivatives_us"].get<double>(), 0.0) << m["model"];
    EXPECT_NEAR(m["second_derivatives_over_aba"].get<double>(),
                m["second_derivatives_us"].get<double>() / m["aba_us"].get<double>(), 1e-9);
    const bool isFloating = m["model"] == "quadruped18" || m["model"] == "floating38";
    floating += isFloating;
    // the floating models' contact Hessians: two point contacts, and the first of their frames
    // held flat, each as a ratio to the first derivatives of the same dynamics
    for (const std::string& kind : std::vector<std::string>{"contact", "flat_contact"}) {
      ASSERT_EQ(m.contains(kind + "_second_derivatives_us"), isFloating) << m["model"];
      if (!isFloating) continue;
      EXPECT_GT(m[kind + "_derivatives_us"].get<double>(), 0.0) << m["model"] << " " << kind;
      EXPECT_GT(m[kind + "_second_derivatives_us"].get<double>(), 0.0) << m["model"] << " " << kind;
      EXPECT_NEAR(m[kind + "_second_derivatives_over_derivatives"].get<double>(),
                  m[kind + "_second_derivatives_us"].get<double>() /
                      m[kind + "_derivatives_us"].get<double>(),
                  1e-9);
    }
  }
  EXPECT_EQ(floating, 2);
}

// `colloco bench gaits --json`: the shipped trot and walk, solved with each Hessian requested in
// the same run; every solve optimal, the ratios the wall times', and each wall time restated in
// calls of the same-run reference.
TEST(BenchGaits, SolvesEachGaitWithEachHessian) {
  const std::string buildType = COLLOCO_BUILD_TYPE;
  const auto r = test::runCommand(std::string("cd ") + COLLOCO_SOURCE_DIR + " && " +
                                  test::collocoBinary() + " bench gaits --repeats 1 --json");
  if (buildType == "Debug" || buildType.empty()) {
    EXPECT_EQ(r.exitCode, 2) << r.out << r.err;
    return;
  }
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["build_type"], buildType);
  const std::vector<std::string> hessians = {"limited_memory", "jacobian_differences", "exact"};
  EXPECT_EQ(j["hessians"].get<std::vector<std::string>>(), hessians);
  ASSERT_EQ(j["gaits"].size(), 2u) << j.dump(2);
  const double before = j["reference"]["before_us"].get<double>();
  const double after = j["reference"]["after_us"].get<double>();
  ASSERT_GT(before, 0.0);
  ASSERT_GT(after, 0.0);
  for (const char* gait : {"trot", "humanoid_walk"}) {
    ASSERT_TRUE(j["gaits"].contains(gait)) << j.dump(2);
    const auto& g = j["gaits"][gait];
    for (const std::string& h : hessians) {
      EXPECT_EQ(g[h]["status"], "optimal") << gait << " " << h;
      EXPECT_GT(g[h]["iterations"].get<int>(), 0) << gait << " " << h;
      EXPECT_GT(g[h]["t_f"].get<double>(), 0.0) << gait << " " << h;
      const double wall = g[h]["wall_s"].get<double>();
      EXPECT_NEAR(g[h]["wall_in_reference_calls"].get<double>(),
                  wall / (1e-6 * 0.5 * (before + after)), 1e-9 * wall / (1e-6 * before));
    }
    EXPECT_NEAR(g["limited_memory_over_jacobian_differences"].get<double>(),
                g["limited_memory"]["wall_s"].get<double>() /
                    g["jacobian_differences"]["wall_s"].get<double>(),
                1e-12);
    EXPECT_NEAR(g["limited_memory_over_jacobian_differences"].get<double>() *
                    g["jacobian_differences_over_limited_memory"].get<double>(),
                1.0, 1e-12);
    EXPECT_NEAR(g["exact_over_limited_memory"].get<double>(),
                g["exact"]["wall_s"].get<double>() / g["limited_memory"]["wall_s"].get<double>(),
                1e-12);
    // the same problem, whichever Hessian: local optima whose objectives are within 15 %
    for (const char* h : {"jacobian_differences", "exact"})
      EXPECT_NEAR(g["limited_memory"]["objective"].get<double>(), g[h]["objective"].get<double>(),
                  0.15 * std::abs(g["limited_memory"]["objective"].get<double>()))
          << gait << " " << h;
  }
}

// `colloco bench kick --json` (without the shooting baseline): the kick at 10 and 60 points with
// the scenario's exact Hessian, and with finite-difference Jacobians of the dynamics, which have
// no second derivatives and so difference their Jacobians for the Hessian; every solve optimal,
// each Hessian named, the same t_f from both derivatives, and the ratios the wall times'.
TEST(BenchKick, SolvesWithExactAndWithFiniteDifferenceDerivatives) {
  const std::string buildType = COLLOCO_BUILD_TYPE;
  const auto r =
      test::runCommand(std::string("cd ") + COLLOCO_SOURCE_DIR + " && " + test::collocoBinary() +
                       " bench kick --no-shooting --repeats 1 --json");
  if (buildType == "Debug" || buildType.empty()) {
    EXPECT_EQ(r.exitCode, 2) << r.out << r.err;
    return;
  }
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* grid : {"10", "60"}) {
    const auto& exact = j[std::string("collocation_") + grid];
    const auto& fd = j[std::string("collocation_") + grid + "_finite_differences"];
    EXPECT_EQ(exact["status"], "optimal") << grid;
    EXPECT_EQ(fd["status"], "optimal") << grid;
    EXPECT_EQ(exact["hessian"], "exact") << grid;
    EXPECT_EQ(fd["hessian"], "jacobian_differences") << grid;
    // the kick's t_f (about 0.228 s) from either derivative: the forward differences' errors
    // (~1e-8 relative in the Jacobian) move the converged t_f by 2e-6 relative at 60 points;
    // bound 1e-5 (a solve of another problem or to another optimum differs by far more)
    EXPECT_NEAR(exact["t_f"].get<double>(), fd["t_f"].get<double>(),
                1e-5 * exact["t_f"].get<double>())
        << grid;
    EXPECT_NEAR(j[std::string("finite_differences_over_exact_") + grid].get<double>(),
                fd["wall_s"].get<double>() / exact["wall_s"].get<double>(), 1e-12)
        << grid;
  }
}

// An unknown Hessian is refused before anything is solved.
TEST(BenchGaits, RefusesAnUnknownHessian) {
  const auto r = test::runCommand(std::string("cd ") + COLLOCO_SOURCE_DIR + " && " +
                                  test::collocoBinary() + " bench gaits --hessian newton --json");
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.err.find("newton"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

}  // namespace
}  // namespace colloco
