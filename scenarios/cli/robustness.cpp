// `colloco robustness SOLUTION.json [--scenario S] [--samples N] [--seed K] [--threads T]
//  [--shard I/N] [--out DIR]`: a robustness sweep of a saved solution (colloco/run/robustness.hpp).
// Writes DIR/robustness.json and DIR/figures/robustness_*.{png,svg}, or with --shard I/N only
// DIR/robustness.shard-I-of-N.json (the partial result of that slice of the jobs).
// `colloco robustness merge PART.json... [--out DIR]` combines the partial files of one sweep
// into DIR/robustness.json and its figures, equal to the single run's.
// DIR defaults to the solution's folder (merge: the first part's folder). Exit codes: 0 done
// (and the pass rate reaches robustness.min_pass_rate when the scenario sets one), 1 below
// min_pass_rate, 2 bad input (nothing is written), 4 an output could not be written.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "colloco/run/robustness.hpp"
#include "colloco/scenario/builder.hpp"
#include "colloco/scenario/solution_paths.hpp"
#include "commands.hpp"
#include "robustness_cli.hpp"
#include "run_scenario.hpp"

namespace colloco::cli {

namespace fs = std::filesystem;

namespace {

struct RobustnessArgs {
  std::string solution, scenario, out, shard;
  int samples = -1, threads = 0, longHorizon = -1;
  long long seed = -1;
  bool noMargins = false, quiet = false;
  std::vector<std::string> parts;
};

std::pair<int, int> parseShard(const std::string& s) {
  int i = 0, n = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%d %c %d %c", &i, &slash, &n, &extra) != 3 || slash != '/' || n < 1 ||
      i < 1 || i > n)
    throw InputError("--shard " + s + ": expected I/N with 1 <= I <= N, e.g. 2/3");
  return {i, n};
}

std::string scenarioOf(const std::string& solutionFile, const std::string& given) {
  return given.empty() ? scenarioOfSolution(readJsonFile(solutionFile), solutionFile) : given;
}

bool robustnessPassed(const nlohmann::json& summary, double minPassRate) {
  return !(minPassRate > 0) || summary["pass_rate"].get<double>() >= minPassRate;
}

}  // namespace

std::string robustnessLine(const nlohmann::json& s) {
  char buf[256];
  std::snprintf(
      buf, sizeof(buf), "robustness: %d/%d samples passed (%.1f %%, Wilson 95 %% %.1f–%.1f %%)",
      s["samples_passed"].get<int>(), s["samples"].get<int>(), 100 * s["pass_rate"].get<double>(),
      100 * s["wilson_95"][0].get<double>(), 100 * s["wilson_95"][1].get<double>());
  std::string line = buf;
  if (!s["breaks_first"].is_null())
    line += "; breaks first: " + s["breaks_first"].get<std::string>();
  return line;
}

nlohmann::json finishRobustness(const nlohmann::json& complete, const fs::path& dir,
                                double minPassRate, const std::string& runId) {
  nlohmann::json summary = run::summarizeRobustness(complete);
  summary["min_pass_rate"] = minPassRate > 0 ? nlohmann::json(minPassRate) : nlohmann::json();
  summary["passed"] = robustnessPassed(summary, minPassRate);
  createDirectories(dir.string());
  const std::vector<std::string> figures =
      run::writeRobustnessFigures((dir / "figures").string(), summary);
  summary["figures"] = nlohmann::json::array();
  for (const auto& f : figures) summary["figures"].push_back("figures/" + f + ".png");
  summary["run_id"] = runId;
  scenario::writeJsonAtomically(summary, (dir / "robustness.json").string());
  return summary;
}

std::function<void(int, int, int)> robustnessProgress(bool quiet, const std::string& name) {
  if (quiet || !isatty(2)) return nullptr;
  return [name](int done, int total, int failed) {
    std::fprintf(stderr, "\r\033[K%s: robustness job %d / %d, %d sample%s failed", name.c_str(),
                 done, total, failed, failed == 1 ? "" : "s");
    if (done == total) std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
  };
}

void addRobustnessCommand(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<RobustnessArgs>();
  auto* sub = app.add_subcommand(
      "robustness", "pass rate, margins and drift of a solution under seeded perturbations");
  sub->add_option("solution", args->solution, "solution.json of colloco optimize or run");
  sub->add_option("--scenario", args->scenario,
                  "scenario with a `robustness` map (default: the one the solution names)");
  sub->add_option("--samples", args->samples, "samples (default: the scenario's)");
  sub->add_option("--seed", args->seed, "seed (default: the scenario's)");
  sub->add_option("--threads", args->threads, "worker threads (default 0: every core)");
  sub->add_option("--shard", args->shard, "evaluate only slice I of N, e.g. 2/3");
  sub->add_option("--out", args->out, "output folder (default: the solution's)");
  sub->add_option("--long-horizon", args->longHorizon,
                  "cycles of the long-horizon replay (default: the scenario's; 0: none)");
  sub->add_flag("--no-margins", args->noMargins, "skip the one-at-a-time margins");
  sub->add_flag("--quiet", args->quiet, "no progress line");
  auto* merge = sub->add_subcommand("merge", "combine the partial files of one sharded sweep");
  merge->add_option("parts", args->parts, "robustness.shard-I-of-N.json files")->required();
  merge->add_option("--out", args->out, "output folder (default: the first part's)");
  merge->callback([args, &exitCode] {
    exitCode = withContext("robustness merge", [&] {
      std::vector<nlohmann::json> parts;
      for (const auto& p : args->parts) parts.push_back(readJsonFile(p));
      nlohmann::json complete;
      try {
        complete = run::mergeRobustnessParts(parts, args->parts);
      } catch (const std::invalid_argument& e) {
        throw InputError(e.what());
      }
      const double minPassRate = complete["sweep"].value("min_pass_rate", 0.0);
      const fs::path dir =
          args->out.empty() ? fs::path(args->parts.front()).parent_path() : fs::path(args->out);
      const nlohmann::json summary = finishRobustness(complete, dir, minPassRate, newRunId());
      if (!args->quiet) std::cerr << robustnessLine(summary) << "\n";
      std::cout << (dir / "robustness.json").string() << "\n";
      return summary["passed"].get<bool>() ? kOk : kValidationFailed;
    });
  });
  sub->callback([args, sub, &exitCode] {
    if (sub->got_subcommand("merge")) return;
    exitCode = withContext(args->solution, [&] {
      if (args->solution.empty()) throw InputError("robustness: give a solution.json");
      std::pair<int, int> shard{1, 1};
      if (!args->shard.empty()) shard = parseShard(args->shard);
      if (args->threads < 0)
        throw InputError("--threads " + std::to_string(args->threads) + ": expected a number >= 0");
      if (args->samples == 0 || args->samples < -1)
        throw InputError("--samples " + std::to_string(args->samples) + ": expected >= 1");
      const std::string scenarioFile = scenarioOf(args->solution, args->scenario);
      const RunScenario sc = loadRunScenario(scenarioFile);
      if (!sc.robustness || sc.robustness.IsNull())
        throw InputError(scenarioFile + ": the scenario has no `robustness` map");
      const run::RobustnessSpec spec = run::robustnessSpec(sc.robustness, sc.file);
      run::SweepOptions opt;
      opt.samples = args->samples;
      opt.seed = args->seed;
      opt.threads = args->threads;
      opt.shardIndex = shard.first;
      opt.shardCount = shard.second;
      opt.noMargins = args->noMargins;
      opt.longHorizonCycles = args->longHorizon;
      opt.progress = robustnessProgress(args->quiet, sc.name);
      nlohmann::json partial;
      try {
        partial = run::robustnessSweep(sc, args->solution, spec, opt);
      } catch (const std::invalid_argument& e) {
        throw InputError(e.what());
      }
      const fs::path dir =
          args->out.empty() ? fs::path(args->solution).parent_path() : fs::path(args->out);
      if (shard.second > 1) {
        createDirectories(dir.string());
        const fs::path file = dir / ("robustness.shard-" + std::to_string(shard.first) + "-of-" +
                                     std::to_string(shard.second) + ".json");
        partial["run_id"] = newRunId();
        scenario::writeJsonAtomically(partial, file.string());
        std::cout << file.string() << "\n";
        return kOk;
      }
      const nlohmann::json summary = finishRobustness(partial, dir, spec.minPassRate, newRunId());
      if (!args->quiet) std::cerr << robustnessLine(summary) << "\n";
      std::cout << (dir / "robustness.json").string() << "\n";
      return summary["passed"].get<bool>() ? kOk : kValidationFailed;
    });
  });
}

}  // namespace colloco::cli
