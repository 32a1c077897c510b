// Small JSON helpers shared by the subcommands.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "colloco/model/model.hpp"

namespace colloco::cli {

/// A number, or null when it is not finite (JSON has no infinity).
inline nlohmann::json jsonNumber(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

/// {joint name: value} in model order.
inline nlohmann::json jointObject(const Model& model, const VecX& x) {
  nlohmann::json j = nlohmann::json::object();
  for (int i = 0; i < model.nv; ++i) j[model.jointName[i]] = x[i];
  return j;
}

/// Rows of a matrix as nested arrays.
inline nlohmann::json matrixJson(const MatX& M) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < M.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < M.cols(); ++j) row.push_back(M(i, j));
    rows.push_back(row);
  }
  return rows;
}

inline std::string joinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

/// Adds "dqdd_dq", "dqdd_dv", "dqdd_dtau" (rows and columns in joint order) to `out`.
void addDerivativesJson(const Model& model, const VecX& q, const VecX& v, const VecX& tau,
                        nlohmann::json& out);

}  // namespace colloco::cli
