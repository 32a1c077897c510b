// The CLI's error context: which exceptions name their file already, and which get the
// command's input files put in front.
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "colloco/dynamics/contact.hpp"
#include "colloco/model/model.hpp"
#include "colloco/mujoco/handle.hpp"
#include "colloco/mujoco/solution_replay.hpp"
#include "colloco/mujoco/video.hpp"
#include "colloco/report/figures.hpp"
#include "colloco/util/yaml_reader.hpp"
#include "commands.hpp"

namespace colloco::cli {

int withContext(const std::string& context, const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError&) {
    throw;
  } catch (const NumericalError&) {
    throw;
  } catch (const OutputError&) {
    throw;
  } catch (const ModelError&) {
    throw;
  } catch (const SingularContactError& e) {
    // a singular contact at a state: the message names the model, the frames and the state
    throw NumericalError(context + ": " + e.what());
  } catch (const InputFileError& e) {
    throw InputError(e.what());
  } catch (const mj::VideoError& e) {
    throw OutputError(e.what());  // names the video's path
  } catch (const report::FigureError& e) {
    throw OutputError(e.what());  // names the figure's path
  } catch (const mj::MujocoError& e) {
    throw InputError(context + ": MuJoCo: " + e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    throw InputError(context + ": " + e.path1().string() + ": " + e.code().message());
  } catch (const YAML::Exception& e) {
    throw InputError(context + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(context + ": " + e.what());
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    const std::string what = e.what();
    // a message that already names the context is left as it is
    if (what.find(context) != std::string::npos) throw InputError(what);
    throw InputError(context + ": " + what);
  }
}

}  // namespace colloco::cli
