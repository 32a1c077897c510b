// `colloco dynamics --derivatives`.
#include "colloco/dynamics/derivatives.hpp"
#include "commands.hpp"
#include "json_util.hpp"

namespace colloco::cli {

void addDerivativesJson(const Model& model, const VecX& q, const VecX& v, const VecX& tau,
                        nlohmann::json& out) {
  Data data(model);
  DerivativeData ddata(model);
  abaDerivatives(model, data, ddata, q, v, tau);
  out["dqdd_dq"] = matrixJson(ddata.dqdd_dq);
  out["dqdd_dv"] = matrixJson(ddata.dqdd_dv);
  out["dqdd_dtau"] = matrixJson(ddata.dqdd_dtau);
}

}  // namespace colloco::cli
