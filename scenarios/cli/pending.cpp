// Subcommands whose implementation lands with later issues: a clear message and exit 2.
#include <iostream>

#include "commands.hpp"

namespace colloco::cli {

void addPendingCommands(CLI::App& app, int& exitCode) {
  const char* pending[][2] = {{"render", "render a replay to video"}};
  for (auto& p : pending) {
    const std::string name = p[0];
    auto* sub = app.add_subcommand(name, p[1]);
    sub->allow_extras();
    sub->callback([name, &exitCode] {
      std::cerr << "colloco " << name << ": not yet available in this version\n";
      exitCode = kBadInput;
    });
  }
}

}  // namespace colloco::cli
