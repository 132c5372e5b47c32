// rotpatch config --print: every option of every stage with its default (or the value of a
// configuration file), the paper section it comes from and what it does.

#include <iostream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/run_config.h"

namespace rotpatch::cli {

void registerConfig(CLI::App& app) {
  struct Opts {
    bool print = false;
    bool json = false;
    std::string file;
  };
  auto opts = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand(
      "config",
      "Show the configuration of `rotpatch run`: every option of every stage with its default, "
      "the paper section it comes from and its flag. The output of --print is itself a TOML "
      "configuration file (rotpatch run MESH --config FILE).");
  cmd->add_flag("--print", opts->print, "Print the configuration (the default action)");
  cmd->add_option("--config", opts->file,
                  "Show this TOML or JSON configuration (defaults for the options it omits) "
                  "instead of the defaults; errors as `rotpatch run` would give them");
  cmd->add_flag("--json", opts->json, "Print JSON (as DIR/config.json) instead of TOML");
  cmd->callback([opts] {
    RunConfig config;
    if (!opts->file.empty()) {
      Status st = loadConfigFile(config, opts->file);
      if (!st) {
        exitCode() = reportFailure(st);
        return;
      }
    }
    if (opts->json) std::cout << configToJson(config).dump(2) << std::endl;
    else std::cout << configToToml(config);
  });
}

}  // namespace rotpatch::cli
