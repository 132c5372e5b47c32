// libFuzzer target: a configuration file (TOML or JSON, by ROTPATCH_FUZZ_EXT) loaded as
// `rotpatch run --config FILE` does, and, when accepted, printed and re-read: what was accepted
// must round-trip through `config --print` (TOML) and config.json to the same configuration.

#include <cstdint>
#include <string>

#include "cli/run_config.h"
#include "tests/fuzz/fuzz_support.h"

#ifndef ROTPATCH_FUZZ_EXT
#error "ROTPATCH_FUZZ_EXT (toml or json) must be defined"
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace rotpatch;
  const std::string path = fuzz::writeScratch("config." ROTPATCH_FUZZ_EXT, data, size);
  try {
    cli::RunConfig config;
    Status st = cli::loadConfigFile(config, path);
    if (!st) {
      if (st.message().rfind(path + ": ", 0) != 0)
        fuzz::contractBroken("message without the file: " + st.message());
      return 0;
    }
    const nlohmann::json j = cli::configToJson(config);
    cli::RunConfig again;
    const std::string toml = fuzz::writeScratch("printed.toml", cli::configToToml(config));
    st = cli::loadConfigFile(again, toml);
    if (!st) fuzz::contractBroken("the printed configuration is refused: " + st.message());
    if (cli::configToJson(again) != j)
      fuzz::contractBroken("the printed configuration reads back differently");
  } catch (const std::exception& e) {
    fuzz::contractBroken(std::string("exception: ") + e.what());
  }
  return 0;
}
