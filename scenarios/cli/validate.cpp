// `colloco validate REPORT.json --scenario SCENARIO.yaml`: judge a replay report against the
// scenario's thresholds again (e.g. after editing them), print the checks, and exit 0 when all
// pass, 1 when one fails. With --write the verdict replaces the report's "validation" (atomically).
#include <fstream>
#include <iostream>

#include "colloco/scenario/builder.hpp"
#include "colloco/scenario/scenario.hpp"
#include "commands.hpp"
#include "run_scenario.hpp"
#include "validation.hpp"

namespace colloco::cli {

void addValidateCommand(CLI::App& app, int& exitCode) {
  struct Args {
    std::string report, scenario;
    bool write = false;
  };
  auto args = std::make_shared<Args>();
  auto* sub = app.add_subcommand("validate", "check a report against a scenario's thresholds");
  sub->add_option("report", args->report, "report.json of colloco run or colloco replay")
      ->required();
  sub->add_option("--scenario", args->scenario, "scenario file with a `validation` map")
      ->required();
  sub->add_flag("--write", args->write, "store the verdict in the report");
  sub->callback([args, &exitCode] {
    exitCode = withContext(args->report + " (scenario " + args->scenario + ")", [&] {
      nlohmann::json report;
      try {
        report = nlohmann::json::parse(readFile(args->report));
      } catch (const nlohmann::json::exception& e) {
        throw InputError(args->report + ": not valid JSON: " + e.what());
      }
      if (!report.is_object() || !report.contains("replay") || !report["replay"].is_object()) {
        throw InputError(args->report + ": expected an object with a \"replay\" object");
      }
      const RunScenario sc = loadRunScenario(args->scenario);
      if (!sc.validation || sc.validation.IsNull()) {
        throw InputError(args->scenario + ": the scenario has no `validation` map");
      }
      const nlohmann::json verdict =
          validateReplay(report["replay"], YamlNode(sc.validation, sc.file, "validation"));
      for (const auto& c : verdict["checks"]) {
        std::cout << (c["passed"].get<bool>() ? "pass  " : "FAIL  ") << c["name"].get<std::string>()
                  << " = " << c["value"].dump() << "  " << c["limit"].dump() << "\n";
      }
      const bool passed = verdict["passed"].get<bool>();
      std::cout << (passed ? "validation passed\n" : "validation FAILED\n");
      if (args->write) {
        report["validation"] = verdict;
        scenario::writeJsonAtomically(report, args->report);
      }
      return passed ? kOk : kValidationFailed;
    });
  });
}

}  // namespace colloco::cli
