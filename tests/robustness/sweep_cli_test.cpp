// `colloco robustness` on a short trot sweep: the trot is solved once; the sweeps replay two
// cycles (a copy of scenarios/trot.yaml with replay.cycles 2 and validation cycles >= 2), six
// samples of five factors, two bisection steps per margin, no long horizon.
//   - a sweep is a function of its seed alone: three shards merged, one thread or two, give the
//     single run's robustness.json byte for byte; another seed draws other factor values;
//   - the verdict can fail: a floor far more slippery than the plan's fails most samples and
//     min_pass_rate; a narrow gain range passes every sample;
//   - robustness.json carries every documented key and the figures exist;
//   - bad input (factor, range, shard, partial files, map, check) exits 2 naming the problem and
//     writes nothing.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "support/run_command.hpp"
#include "support/scenario_copy.hpp"

namespace colloco {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const std::string kSource = COLLOCO_SOURCE_DIR;

// The sweep of the fixture's scenario: five factors of modest range (plant, floor, controller,
// start, push).
const std::string kSweep =
    "robustness:\n"
    "  samples: 6\n"
    "  seed: 1\n"
    "  bisections: 2\n"
    "  long_horizon_cycles: 0\n"
    "  factors:\n"
    "    mass: {uniform: [0.95, 1.05]}\n"
    "    friction: {uniform: [0.7, 1.0]}\n"
    "    latency: {uniform: [0, 0.001]}\n"
    "    initial_angle: {uniform: [-0.005, 0.005]}\n"
    "    push: {uniform: [0, 1]}\n";
const std::vector<std::string> kSweepFactors = {"mass", "friction", "latency", "initial_angle",
                                                "push"};

// A robustness map of six samples, two bisection steps, no long horizon, with the given
// further lines (two spaces in) and factor lines (four spaces in).
std::string sweepMap(const std::string& extra, const std::string& factors) {
  return "robustness:\n  samples: 6\n  bisections: 2\n  long_horizon_cycles: 0\n" + extra +
         "  factors:\n" + factors;
}

json readJson(const std::string& path) {
  return json::parse(test::readText(path));
}

// robustness.json's text without its "run_id" (each command writes its own), which must be there
std::string withoutRunId(const std::string& path) {
  json j = readJson(path);
  EXPECT_TRUE(j.contains("run_id") && j["run_id"].is_string()) << path;
  j.erase("run_id");
  return j.dump(1);
}

bool absentOrEmpty(const std::string& dir) {
  return !fs::exists(dir) || (fs::is_directory(dir) && fs::is_empty(dir));
}

// The 1-based number of the first line of `text` that contains `needle` (0: none).
int lineOf(const std::string& text, const std::string& needle) {
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (line.find(needle) != std::string::npos) return n;
  return 0;
}

bool contains(const json& array, const json& value) {
  return std::find(array.begin(), array.end(), value) != array.end();
}

// Bad input: exit code 2, each needle in the message, nothing in the output folder.
void expectBadInput(const test::CommandResult& r, const std::string& out,
                    const std::vector<std::string>& needles) {
  EXPECT_EQ(r.exitCode, 2) << r.out << r.err;
  for (const auto& n : needles)
    EXPECT_NE(r.err.find(n), std::string::npos) << "the message lacks '" << n << "':\n" << r.err;
  EXPECT_TRUE(absentOrEmpty(out)) << out << " was written";
}

// The margins of a summary: one per factor and direction in which its sampled range leaves
// the nominal value, each limit between the nominal value and the end of the search.
void expectMarginsCoverFactors(const json& summary) {
  std::set<std::pair<std::string, std::string>> expected, found;
  for (const auto& f : summary.at("factors")) {
    const double a = f["parameters"][0].get<double>(), b = f["parameters"][1].get<double>();
    const bool uniform = f["distribution"] == "uniform";
    const double lower = uniform ? a : a - 3 * b, upper = uniform ? b : a + 3 * b;
    const double nominal = f["nominal"].get<double>();
    if (lower < nominal) expected.insert({f["name"].get<std::string>(), "down"});
    if (upper > nominal) expected.insert({f["name"].get<std::string>(), "up"});
  }
  for (const auto& m : summary.at("margins")) {
    ASSERT_FALSE(m.contains("error")) << m.dump();
    found.insert({m["factor"].get<std::string>(), m["direction"].get<std::string>()});
    const double nominal = m["nominal"].get<double>(), end = m["searched_to"].get<double>();
    const double limit = m["limit"].get<double>();
    EXPECT_GE(limit, std::min(nominal, end)) << m.dump();
    EXPECT_LE(limit, std::max(nominal, end)) << m.dump();
    EXPECT_EQ(m["direction"] == "up", end > nominal) << m.dump();
    if (m["bracketed"].get<bool>()) {
      // the first failing value lies beyond the limit, towards the end of the search
      const double bad = m["first_failing"].get<double>();
      EXPECT_GT(std::abs(bad - nominal), std::abs(limit - nominal)) << m.dump();
      EXPECT_FALSE(m["failed_check"].get<std::string>().empty()) << m.dump();
    } else {
      EXPECT_DOUBLE_EQ(limit, end) << m.dump();
    }
  }
  EXPECT_EQ(found, expected);
  EXPECT_EQ(summary["margins"].size(), expected.size());
}

class RobustnessCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = test::makeTempDir("robustness_cli");
    YAML::Node doc = test::portableScenario(kSource + "/scenarios/trot.yaml");
    doc.remove("robustness");
    doc["replay"]["cycles"] = 2;
    doc["validation"]["cycles"]["min"] = 2;
    YAML::Emitter e;
    e << doc;
    base_ = std::string(e.c_str()) + "\n";
    scenario_ = writeScenario("short", kSweep);
    solution_ = dir_ + "/plan/solution.json";
    const auto r = test::runCommand(test::collocoBinary() + " optimize " + scenario_ +
                                    " --quiet --out " + dir_ + "/plan");
    solveLog_ = r.out + r.err;
    solved_ = r.exitCode == 0 && fs::exists(solution_);
  }

  void SetUp() override { ASSERT_TRUE(solved_) << "the trot did not solve:\n" << solveLog_; }

  // The short trot with `robustness` (a map's text, or nothing) as DIR/NAME.yaml.
  static std::string writeScenario(const std::string& name, const std::string& robustness) {
    const std::string file = dir_ + "/" + name + ".yaml";
    test::writeFile(file, base_ + robustness);
    return file;
  }

  // `colloco robustness` of the trot's solution with `args`.
  static test::CommandResult robustness(const std::string& args) {
    return test::runCommand(test::collocoBinary() + " robustness " + solution_ + " --quiet " +
                            args);
  }

  static test::CommandResult merge(const std::vector<std::string>& parts, const std::string& out) {
    std::string cmd = test::collocoBinary() + " robustness merge";
    for (const auto& p : parts) cmd += " " + p;
    return test::runCommand(cmd + " --out " + out);
  }

  // The unsharded sweep of the fixture's scenario (margins included), run once.
  static std::string singleRun() {
    const std::string out = dir_ + "/single";
    if (!fs::exists(out + "/robustness.json")) {
      const auto r = robustness("--out " + out);
      EXPECT_EQ(r.exitCode, 0) << r.err;
    }
    return out;
  }

  // Partial files of two sweeps that differ in their seed only (2 samples, no margins, 2 shards).
  static std::string partial(int seed, int shard) {
    const std::string out = dir_ + "/parts_seed" + std::to_string(seed);
    const std::string file = out + "/robustness.shard-" + std::to_string(shard) + "-of-2.json";
    if (!fs::exists(file)) {
      const auto r = robustness("--no-margins --samples 2 --seed " + std::to_string(seed) +
                                " --shard " + std::to_string(shard) + "/2 --out " + out);
      EXPECT_EQ(r.exitCode, 0) << r.err;
    }
    return file;
  }

  static std::string dir_, base_, scenario_, solution_, solveLog_;
  static bool solved_;
};

std::string RobustnessCli::dir_, RobustnessCli::base_, RobustnessCli::scenario_,
    RobustnessCli::solution_, RobustnessCli::solveLog_;
bool RobustnessCli::solved_ = false;

TEST_F(RobustnessCli, ShardsMergeToTheSingleRun) {
  const std::string single = singleRun();
  const std::string parts = dir_ + "/shards";
  std::vector<std::string> files;
  size_t jobs = 0, total = 0;
  for (int i = 1; i <= 3; ++i) {
    const auto r = robustness("--shard " + std::to_string(i) + "/3 --out " + parts);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const std::string file = parts + "/robustness.shard-" + std::to_string(i) + "-of-3.json";
    EXPECT_NE(r.out.find(file), std::string::npos) << r.out;
    const json p = readJson(file);
    EXPECT_EQ(p["sweep"]["shard"], i);
    EXPECT_EQ(p["sweep"]["shards"], 3);
    total = p["sweep"]["jobs"].get<size_t>();
    for (const auto& j : p["jobs"]) EXPECT_EQ(j["job"].get<int>() % 3, i - 1) << file;
    jobs += p["jobs"].size();
    files.push_back(file);
  }
  // nominal + 6 samples + 7 margins: mass and initial_angle both ways, friction down (the
  // replay's 1.0 is its top), latency and push up (their nominal 0 is their bottom)
  EXPECT_EQ(total, 1u + 6u + 7u);
  EXPECT_EQ(jobs, total);
  EXPECT_FALSE(fs::exists(parts + "/robustness.json"));  // a shard writes only its part

  // in another order than the shards'
  const std::string merged = dir_ + "/merged";
  const auto m = merge({files[2], files[0], files[1]}, merged);
  ASSERT_EQ(m.exitCode, 0) << m.err;
  EXPECT_NE(readJson(merged + "/robustness.json")["run_id"],
            readJson(single + "/robustness.json")["run_id"]);
  const std::string a = withoutRunId(merged + "/robustness.json");
  ASSERT_GT(a.size(), 100u);
  EXPECT_TRUE(a == withoutRunId(single + "/robustness.json"))
      << "the merged robustness.json differs from the single run's";
  for (const char* f : {"robustness_pass_rate", "robustness_metrics", "robustness_margins"})
    EXPECT_TRUE(fs::exists(merged + "/figures/" + f + ".png")) << f;
}

TEST_F(RobustnessCli, ThreadCountDoesNotChangeTheResult) {
  const auto one = robustness("--no-margins --threads 1 --out " + dir_ + "/threads1");
  const auto two = robustness("--no-margins --threads 2 --out " + dir_ + "/threads2");
  ASSERT_EQ(one.exitCode, 0) << one.err;
  ASSERT_EQ(two.exitCode, 0) << two.err;
  const std::string a = withoutRunId(dir_ + "/threads1/robustness.json");
  EXPECT_EQ(readJson(dir_ + "/threads1/robustness.json")["samples"], 6);
  EXPECT_TRUE(a == withoutRunId(dir_ + "/threads2/robustness.json"))
      << "robustness.json differs between 1 and 2 threads";
}

TEST_F(RobustnessCli, SeedChoosesTheSamples) {
  const auto a = robustness("--no-margins --samples 3 --seed 3 --out " + dir_ + "/seed3a");
  const auto b = robustness("--no-margins --samples 3 --seed 3 --out " + dir_ + "/seed3b");
  const auto c = robustness("--no-margins --samples 3 --seed 4 --out " + dir_ + "/seed4");
  ASSERT_EQ(a.exitCode, 0) << a.err;
  ASSERT_EQ(b.exitCode, 0) << b.err;
  ASSERT_EQ(c.exitCode, 0) << c.err;
  const json ja = readJson(dir_ + "/seed3a/robustness.json");
  const json jb = readJson(dir_ + "/seed3b/robustness.json");
  const json jc = readJson(dir_ + "/seed4/robustness.json");
  EXPECT_EQ(ja["seed"], 3);
  EXPECT_EQ(jc["seed"], 4);
  EXPECT_EQ(ja["sample_results"], jb["sample_results"]);
  ASSERT_EQ(ja["sample_results"].size(), 3u);
  ASSERT_EQ(jc["sample_results"].size(), 3u);
  for (size_t i = 0; i < 3; ++i)
    for (const auto& f : kSweepFactors)
      EXPECT_NE(ja["sample_results"][i]["factors"][f], jc["sample_results"][i]["factors"][f])
          << "sample " << i << ", " << f;
}

TEST_F(RobustnessCli, ReportHasEveryKeyAndFigure) {
  const std::string out = singleRun();
  const json s = readJson(out + "/robustness.json");
  for (const char* k :
       {"pass_rate", "wilson_95", "samples", "samples_passed", "metrics", "failures", "sensitivity",
        "margins", "breaks_first", "long_horizon", "sample_results", "nominal", "figures"})
    EXPECT_TRUE(s.contains(k)) << k;
  EXPECT_EQ(s["samples"], 6);
  const int passed = s["samples_passed"].get<int>();
  EXPECT_GE(passed, 0);
  EXPECT_LE(passed, 6);
  const double p = s["pass_rate"].get<double>();
  EXPECT_DOUBLE_EQ(p, passed / 6.0);
  ASSERT_EQ(s["wilson_95"].size(), 2u);
  EXPECT_LE(s["wilson_95"][0].get<double>(), p);
  EXPECT_GE(s["wilson_95"][1].get<double>(), p);
  EXPECT_LT(s["wilson_95"][0].get<double>(), s["wilson_95"][1].get<double>());
  EXPECT_EQ(s["failures"].size(), static_cast<size_t>(6 - passed));

  ASSERT_FALSE(s["metrics"].empty());
  for (auto it = s["metrics"].begin(); it != s["metrics"].end(); ++it) {
    const json& m = it.value();
    if (m.contains("true_fraction")) {
      EXPECT_GE(m["true_fraction"].get<double>(), 0.0) << it.key();
      EXPECT_LE(m["true_fraction"].get<double>(), 1.0) << it.key();
    } else {
      for (const char* k : {"median", "p95", "worst"}) EXPECT_TRUE(m.contains(k)) << it.key() << k;
      EXPECT_LE(m["median"].get<double>(), m["p95"].get<double>()) << it.key();
    }
  }
  // the judged checks by default: the scenario's without the two plant-against-plan ratios
  EXPECT_TRUE(s["metrics"].contains("joint_rms_rad"));
  EXPECT_TRUE(s["metrics"].contains("fell"));
  EXPECT_FALSE(s["metrics"].contains("support_force_ratio"));
  EXPECT_FALSE(s["metrics"].contains("friction_ratio"));

  ASSERT_EQ(s["sensitivity"].size(), kSweepFactors.size());
  for (const auto& e : s["sensitivity"]) EXPECT_TRUE(e.contains("correlation_with_failure"));
  expectMarginsCoverFactors(s);
  EXPECT_TRUE(s["breaks_first"].is_null() || s["breaks_first"].is_string());
  EXPECT_TRUE(s["long_horizon"].is_null());  // long_horizon_cycles: 0
  ASSERT_EQ(s["sample_results"].size(), 6u);
  for (const auto& r : s["sample_results"])
    for (const auto& f : kSweepFactors) EXPECT_TRUE(r["factors"].contains(f)) << f;

  for (const char* f : {"robustness_pass_rate", "robustness_metrics", "robustness_margins"}) {
    for (const char* ext : {".png", ".svg"}) {
      const std::string file = out + "/figures/" + f + ext;
      EXPECT_TRUE(fs::exists(file) && fs::file_size(file) > 0) << file;
    }
    EXPECT_TRUE(contains(s["figures"], std::string("figures/") + f + ".png")) << f;
  }
  // axes with units, and the margins' rows named by factor
  const std::string metrics = test::readText(out + "/figures/robustness_metrics.svg");
  EXPECT_NE(metrics.find("joint_rms_rad [rad]"), std::string::npos);
  EXPECT_NE(metrics.find("samples [count]"), std::string::npos);
  EXPECT_NE(test::readText(out + "/figures/robustness_pass_rate.svg").find("pass rate [fraction]"),
            std::string::npos);
  const std::string margins = test::readText(out + "/figures/robustness_margins.svg");
  for (const auto& f : kSweepFactors) {
    // the factor's tick label and its legend entry
    const std::string text = ">" + f + "<";
    const size_t first = margins.find(text);
    ASSERT_NE(first, std::string::npos) << f;
    EXPECT_NE(margins.find(text, first + 1), std::string::npos) << f;
  }
}

TEST_F(RobustnessCli, IcyFloorFailsTheVerdict) {
  // friction 0.02–0.05 against the plan's 0.5 and the replay's 1.0
  const std::string file = writeScenario(
      "icy", sweepMap("  min_pass_rate: 0.9\n", "    friction: {uniform: [0.02, 0.05]}\n"));
  const auto r = robustness("--scenario " + file + " --out " + dir_ + "/icy");
  EXPECT_EQ(r.exitCode, 1) << r.err;
  const json s = readJson(dir_ + "/icy/robustness.json");
  EXPECT_LT(s["pass_rate"].get<double>(), 0.5);
  EXPECT_EQ(s["passed"], false);
  EXPECT_DOUBLE_EQ(s["min_pass_rate"].get<double>(), 0.9);
  // the first failure of each failed sample is one of the checks that judged it
  json judged = json::array();
  for (const auto& c : s["nominal"]["checks"]) judged.push_back(c["name"]);
  ASSERT_FALSE(s["failures"].empty());
  for (const auto& f : s["failures"]) {
    const json& first = f["first_failure"]["check"];
    ASSERT_TRUE(first.is_string()) << f.dump();
    EXPECT_TRUE(contains(judged, first)) << f.dump();
    EXPECT_TRUE(first == "fell" || contains(f["failed_checks"], first)) << f.dump();
    // a fall, or an error measure that builds up over the run, comes with the time from which
    // it failed, inside the replay
    const json& when = f["first_failure"]["time_s"];
    const bool timed = first == "fell" || first == "joint_rms_rad" ||
                       first == "base_orientation_rms_rad" || first == "base_height_rms_m" ||
                       first == "forward_speed_error_relative" || first == "contact_agreement" ||
                       first == "forward_speed_error_cycle_mean_relative";
    EXPECT_EQ(when.is_number(), timed) << f.dump();
    if (when.is_number()) {
      EXPECT_GE(when.get<double>(), 0.0) << f.dump();
      EXPECT_LE(when.get<double>(), 1.0 + 1e-9) << f.dump();  // two cycles of 0.5 s
    }
  }
  // the nominal friction is above the sampled range: the only margin is downwards, and it breaks
  expectMarginsCoverFactors(s);
  ASSERT_EQ(s["margins"].size(), 1u);
  EXPECT_EQ(s["margins"][0]["direction"], "down");
  EXPECT_EQ(s["margins"][0]["bracketed"], true);
  EXPECT_EQ(s["breaks_first"], "friction (down)");
}

// A failed speed, cycle-speed or contact-agreement check comes with the time from which its
// running value (the base's forward travel against the plan's since the start; the mean of the
// completed cycles' speed errors; the fraction of samples whose contact states agree) stayed
// beyond its limit. Each scenario judges by one check, whose limit no replay meets.
TEST_F(RobustnessCli, SpeedAndContactFailuresHaveTheirTimes) {
  for (const auto& [check, bound, value] :
       {std::tuple<std::string, std::string, double>{"forward_speed_error_relative", "max", 1e-9},
        {"contact_agreement", "min", 0.999999},
        {"forward_speed_error_cycle_mean_relative", "max", 1e-9}}) {
    YAML::Node doc = YAML::Load(base_);
    YAML::Node validation;
    validation["cycles"]["min"] = 2;
    validation[check][bound] = value;
    doc["validation"] = validation;
    YAML::Emitter e;
    e << doc;
    const std::string file = dir_ + "/strict_" + check + ".yaml";
    test::writeFile(file,
                    std::string(e.c_str()) +
                        "\nrobustness:\n  samples: 3\n  margins: false\n  min_pass_rate: 0.9\n"
                        "  long_horizon_cycles: 0\n"
                        "  factors:\n    kp: {uniform: [0.95, 1.05]}\n");
    const auto r = robustness("--scenario " + file + " --out " + dir_ + "/strict_" + check);
    EXPECT_EQ(r.exitCode, 1) << r.err;
    const json s = readJson(dir_ + "/strict_" + check + "/robustness.json");
    ASSERT_EQ(s["failures"].size(), 3u) << check;
    for (const auto& f : s["failures"]) {
      EXPECT_EQ(f["first_failure"]["check"], check) << f.dump();
      const json& when = f["first_failure"]["time_s"];
      ASSERT_TRUE(when.is_number()) << f.dump();
      EXPECT_GE(when.get<double>(), 0.0) << f.dump();
      EXPECT_LE(when.get<double>(), 1.0 + 1e-9) << f.dump();  // two cycles of 0.5 s
    }
  }
}

TEST_F(RobustnessCli, NarrowGainRangePasses) {
  const std::string file = writeScenario(
      "benign", sweepMap("  min_pass_rate: 0.9\n", "    kp: {uniform: [0.95, 1.05]}\n"));
  const auto r = robustness("--scenario " + file + " --out " + dir_ + "/benign");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  const json s = readJson(dir_ + "/benign/robustness.json");
  EXPECT_DOUBLE_EQ(s["pass_rate"].get<double>(), 1.0);
  EXPECT_EQ(s["samples_passed"], 6);
  EXPECT_EQ(s["passed"], true);
  EXPECT_TRUE(s["failures"].empty());
  EXPECT_DOUBLE_EQ(s["wilson_95"][1].get<double>(), 1.0);
  expectMarginsCoverFactors(s);
  EXPECT_EQ(s["margins"].size(), 2u);  // kp down and up
}

TEST_F(RobustnessCli, UnknownFactorIsBadInput) {
  const std::string map = sweepMap("",
                                   "    mass: {uniform: [0.9, 1.1]}\n"
                                   "    gravity: {uniform: [0.9, 1.1]}\n");
  const std::string file = writeScenario("unknown_factor", map);
  const int line = lineOf(test::readText(file), "gravity:");
  ASSERT_GT(line, 0);
  const std::string out = dir_ + "/bad_unknown_factor";
  expectBadInput(robustness("--scenario " + file + " --out " + out), out,
                 {"unknown factor 'gravity'", file + ":" + std::to_string(line)});
}

TEST_F(RobustnessCli, NegativeRangeIsBadInput) {
  const std::string file =
      writeScenario("negative_latency", sweepMap("", "    latency: {uniform: [-0.001, 0.002]}\n"));
  const int line = lineOf(test::readText(file), "latency:");
  ASSERT_GT(line, 0);
  const std::string out = dir_ + "/bad_negative_latency";
  expectBadInput(robustness("--scenario " + file + " --out " + out), out,
                 {"'latency' must lie in [0", file + ":" + std::to_string(line)});
}

TEST_F(RobustnessCli, ReversedRangeIsBadInput) {
  const std::string file =
      writeScenario("reversed_mass", sweepMap("", "    mass: {uniform: [1.1, 0.9]}\n"));
  const int line = lineOf(test::readText(file), "mass:");
  ASSERT_GT(line, 0);
  const std::string out = dir_ + "/bad_reversed_mass";
  expectBadInput(robustness("--scenario " + file + " --out " + out), out,
                 {"expected lo <= hi", file + ":" + std::to_string(line)});
}

TEST_F(RobustnessCli, ShardOutsideOneToNIsBadInput) {
  for (const char* shard : {"4/3", "0/3"}) {
    const std::string out = dir_ + "/bad_shard_" + std::string(1, shard[0]);
    expectBadInput(robustness(std::string("--shard ") + shard + " --out " + out), out,
                   {std::string("--shard ") + shard, "1 <= I <= N"});
  }
}

TEST_F(RobustnessCli, MergeOfDifferentSweepsIsBadInput) {
  const std::string a = partial(1, 1), b = partial(2, 2);
  const std::string out = dir_ + "/bad_merge_seeds";
  expectBadInput(merge({a, b}, out), out, {b + " belongs to another sweep than " + a});
}

TEST_F(RobustnessCli, MergeWithAShardMissingIsBadInput) {
  const std::string out = dir_ + "/bad_merge_missing";
  expectBadInput(merge({partial(1, 1)}, out), out, {"shards 2 of 2 are missing"});
}

TEST_F(RobustnessCli, MergeOfTheSameShardTwiceIsBadInput) {
  const std::string a = partial(1, 1), b = partial(1, 2);
  const std::string copy = dir_ + "/parts_copy/robustness.shard-1-of-2.json";
  fs::create_directories(fs::path(copy).parent_path());
  fs::copy_file(a, copy, fs::copy_options::overwrite_existing);
  const std::string out = dir_ + "/bad_merge_repeated";
  expectBadInput(merge({a, b, copy}, out), out, {copy + " repeats shard 1/2 of " + a});
}

TEST_F(RobustnessCli, ScenarioWithoutRobustnessMapIsBadInput) {
  const std::string file = writeScenario("no_map", "");
  const std::string out = dir_ + "/bad_no_map";
  expectBadInput(robustness("--scenario " + file + " --out " + out), out,
                 {file, "no `robustness` map"});
}

TEST_F(RobustnessCli, UnknownCheckIsBadInput) {
  const std::string file =
      writeScenario("unknown_check",
                    sweepMap("  checks: [no_such_check]\n", "    mass: {uniform: [0.9, 1.1]}\n"));
  const std::string out = dir_ + "/bad_unknown_check";
  expectBadInput(robustness("--scenario " + file + " --out " + out), out,
                 {"'no_such_check' is not a check", file + ":", "robustness.checks[0]"});
}

// Uneven terrain: the floor becomes a height field, flat for the unperturbed replay (which then
// matches the plane's verdict) and seeded noise for the samples, which changes what MuJoCo does;
// the same seed gives the same floor.
TEST_F(RobustnessCli, TerrainIsSeededNoiseOnAHeightField) {
  const std::string file =
      writeScenario("terrain", sweepMap("", "    terrain: {uniform: [0.002, 0.004]}\n"));
  json runs[2];
  for (int k = 0; k < 2; ++k) {
    const std::string out = dir_ + "/terrain" + std::to_string(k);
    const auto r = robustness("--scenario " + file + " --samples 3 --no-margins --out " + out);
    ASSERT_TRUE(r.exitCode == 0 || r.exitCode == 1) << r.err;
    runs[k] = readJson(out + "/robustness.json");
  }
  EXPECT_NE(runs[0]["run_id"], runs[1]["run_id"]);
  runs[0].erase("run_id");
  runs[1].erase("run_id");
  EXPECT_EQ(runs[0].dump(), runs[1].dump());
  const json& s = runs[0];
  ASSERT_EQ(s["sample_results"].size(), 3u);
  EXPECT_TRUE(s["nominal"]["passed"].get<bool>()) << s["nominal"].dump();
  const double flat = s["nominal"]["metrics"]["joint_rms_rad"].get<double>();
  for (const auto& smp : s["sample_results"]) {
    const double h = smp["factors"]["terrain"].get<double>();
    EXPECT_GE(h, 0.002);
    EXPECT_LE(h, 0.004);
    EXPECT_NE(smp["metrics"]["joint_rms_rad"].get<double>(), flat) << smp.dump();
  }
}

}  // namespace
}  // namespace colloco
