// summarizeRobustness on hand-made complete sweep documents: the pass rate and its Wilson score
// interval against the closed form, the interval's clamping at 0 and 1, the failures and the
// sensitivity ranking, and the refusal of an incomplete document.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "colloco/run/robustness.hpp"

namespace colloco {
namespace {

using json = nlohmann::json;

// A complete document of `n` samples; sample i passes when passes(i). Factor "mass" takes the
// value 0.9 + 0.2 i / n, factor "push" a value that does not depend on i's order (i mod 7).
template <class Passes>
json completeSweep(int n, Passes passes) {
  json sweep;
  sweep["kind"] = "colloco.robustness.partial";
  sweep["sweep"] = {{"fingerprint", "0123456789abcdef"},
                    {"scenario", "hand_made"},
                    {"samples", n},
                    {"seed", 1},
                    {"jobs", n},
                    {"shard", 1},
                    {"shards", 1},
                    {"factors", json::array({{{"name", "mass"},
                                              {"distribution", "uniform"},
                                              {"parameters", {0.9, 1.1}},
                                              {"nominal", 1.0}},
                                             {{"name", "push"},
                                              {"distribution", "uniform"},
                                              {"parameters", {0.0, 6.0}},
                                              {"nominal", 0.0}}})},
                    {"push_duration_s", 0.1},
                    {"long_horizon_cycles", 0},
                    {"min_pass_rate", 0.0},
                    {"replay_cycles", 2}};
  json jobs = json::array();
  for (int i = 0; i < n; ++i) {
    const bool ok = passes(i);
    json j;
    j["job"] = i;
    j["kind"] = "sample";
    j["index"] = i;
    j["factors"] = {{"mass", 0.9 + 0.2 * i / n}, {"push", double(i % 7)}};
    j["passed"] = ok;
    j["failed_checks"] = ok ? json::array() : json::array({"joint_rms_rad"});
    j["first_failure"] =
        ok ? json(nullptr) : json({{"check", "joint_rms_rad"}, {"time_s", nullptr}});
    j["metrics"] = {{"joint_rms_rad", ok ? 0.01 : 0.08}, {"fell", false}};
    jobs.push_back(j);
  }
  sweep["jobs"] = jobs;
  return sweep;
}

// The Wilson score interval of k successes in n trials at z, from its closed form.
std::pair<double, double> wilson(int k, int n, double z) {
  const double p = double(k) / n;
  const double centre = (p + z * z / (2.0 * n)) / (1.0 + z * z / n);
  const double half =
      z / (1.0 + z * z / n) * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * double(n)));
  return {centre - half, centre + half};
}

TEST(RobustnessSummary, WilsonIntervalMatchesClosedForm) {
  // 180 of 200 samples pass: the last 20 (the heaviest) fail
  const json s = run::summarizeRobustness(completeSweep(200, [](int i) { return i < 180; }));
  EXPECT_EQ(s["samples"], 200);
  EXPECT_EQ(s["samples_passed"], 180);
  EXPECT_EQ(s["samples_failed"], 20);
  EXPECT_DOUBLE_EQ(s["pass_rate"].get<double>(), 0.9);
  const auto [lo, hi] = wilson(180, 200, 1.959964);
  ASSERT_EQ(s["wilson_95"].size(), 2u);
  EXPECT_NEAR(s["wilson_95"][0].get<double>(), lo, 1e-12);
  EXPECT_NEAR(s["wilson_95"][1].get<double>(), hi, 1e-12);
  // the published values for p = 0.9, n = 200
  EXPECT_NEAR(lo, 0.851, 1e-3);
  EXPECT_NEAR(hi, 0.934, 1e-3);
  // not the normal-approximation (Wald) interval, which is symmetric about p
  EXPECT_GT(std::abs((0.9 - lo) - (hi - 0.9)), 1e-3);
}

TEST(RobustnessSummary, WilsonIntervalStaysInsideZeroOne) {
  const json none = run::summarizeRobustness(completeSweep(10, [](int) { return false; }));
  EXPECT_DOUBLE_EQ(none["pass_rate"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(none["wilson_95"][0].get<double>(), 0.0);
  EXPECT_NEAR(none["wilson_95"][1].get<double>(), wilson(0, 10, 1.959964).second, 1e-12);
  EXPECT_GT(none["wilson_95"][1].get<double>(), 0.2);  // 10 failures do not prove a 0 % rate

  const json all = run::summarizeRobustness(completeSweep(10, [](int) { return true; }));
  EXPECT_DOUBLE_EQ(all["pass_rate"].get<double>(), 1.0);
  EXPECT_NEAR(all["wilson_95"][0].get<double>(), wilson(10, 10, 1.959964).first, 1e-12);
  EXPECT_LT(all["wilson_95"][0].get<double>(), 0.8);
  EXPECT_DOUBLE_EQ(all["wilson_95"][1].get<double>(), 1.0);
}

TEST(RobustnessSummary, FailuresAndSensitivityFollowTheSamples) {
  const json s = run::summarizeRobustness(completeSweep(200, [](int i) { return i < 180; }));
  ASSERT_EQ(s["failures"].size(), 20u);
  for (const auto& f : s["failures"]) {
    EXPECT_GE(f["index"].get<int>(), 180);
    EXPECT_EQ(f["first_failure"]["check"], "joint_rms_rad");
  }
  EXPECT_EQ(s["first_failed_check_counts"]["joint_rms_rad"], 20);
  // the heaviest samples fail: mass ranks first, with every failure in its upper half
  ASSERT_EQ(s["sensitivity"].size(), 2u);
  EXPECT_EQ(s["sensitivity"][0]["factor"], "mass");
  EXPECT_GT(s["sensitivity"][0]["correlation_with_failure"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(s["sensitivity"][0]["pass_rate_lower_half"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(s["sensitivity"][0]["pass_rate_upper_half"].get<double>(), 0.8);
  // metric distributions: numbers get quantiles, booleans the share that is true
  EXPECT_DOUBLE_EQ(s["metrics"]["joint_rms_rad"]["median"].get<double>(), 0.01);
  EXPECT_DOUBLE_EQ(s["metrics"]["joint_rms_rad"]["max"].get<double>(), 0.08);
  EXPECT_DOUBLE_EQ(s["metrics"]["fell"]["true_fraction"].get<double>(), 0.0);
}

TEST(RobustnessSummary, IncompleteDocumentIsRejected) {
  json partial = completeSweep(10, [](int) { return true; });
  partial["jobs"].erase(partial["jobs"].begin() + 3);
  EXPECT_THROW(run::summarizeRobustness(partial), std::invalid_argument);
  json shard = completeSweep(10, [](int) { return true; });
  shard["sweep"]["shards"] = 2;
  EXPECT_THROW(run::summarizeRobustness(shard), std::invalid_argument);
}

}  // namespace
}  // namespace colloco
