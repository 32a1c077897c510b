// The robustness sweep's outputs, shared by `colloco robustness` and `colloco run`.
#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

namespace colloco::cli {

/// One line: samples passed, pass rate with its Wilson interval, the factor that breaks first.
std::string robustnessLine(const nlohmann::json& summary);

/// robustness.json of a complete sweep (summarizeRobustness, plus "min_pass_rate", "passed",
/// "figures" and "run_id", the id of the command writing it) written atomically to DIR with its
/// figures in DIR/figures. Returns it.
nlohmann::json finishRobustness(const nlohmann::json& complete, const std::filesystem::path& dir,
                                double minPassRate, const std::string& runId);

/// A live progress line on a terminal (null when quiet or not on a terminal).
std::function<void(int, int, int)> robustnessProgress(bool quiet, const std::string& name);

}  // namespace colloco::cli
