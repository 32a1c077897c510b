// `colloco dynamics --derivatives`.
#include "commands.hpp"
#include "json_util.hpp"

namespace colloco::cli {

void addDerivativesJson(const Model&, const VecX&, const VecX&, const VecX&, nlohmann::json&) {
  throw InputError("--derivatives: the derivative algorithms are not in this build yet");
}

}  // namespace colloco::cli
