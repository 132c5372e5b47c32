// libFuzzer target: the command line of `rotpatch run` (every configuration flag, --config
// excluded) and of `rotpatch export`, the input split into arguments at NUL and newline bytes.
// Parsing may refuse (CLI11's ParseError, then exit 2) and the options may be refused with a
// Status; anything else thrown, a crash or undefined behaviour is a finding.

#include <cstdint>
#include <string>
#include <vector>

#include "cli/export_options.h"
#include "cli/run_config.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace rotpatch;
  std::vector<std::string> args{"rotpatch"};
  std::string current;
  for (size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\0' || c == '\n') {
      args.push_back(current);
      current.clear();
    } else {
      current += c;
    }
  }
  if (!current.empty()) args.push_back(current);
  for (const auto& a : args)
    if (a == "--config" || a.rfind("--config=", 0) == 0) return 0;  // files: fuzz_config
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());

  CLI::App app{"rotpatch", "rotpatch"};
  app.require_subcommand(1);
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet, "");
  auto* run = app.add_subcommand("run", "");
  std::string mesh, out;
  run->add_option("mesh", mesh, "")->required();
  run->add_option("--out", out, "");
  cli::RunFlags runFlags;
  runFlags.add(run);
  auto* exp = app.add_subcommand("export", "");
  std::string fabdir;
  exp->add_option("fabdir", fabdir, "")->required();
  cli::ExportFlags exportFlags;
  cli::addExportFlags(exp, exportFlags);
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError&) {
    return 0;
  }
  try {
    if (run->parsed()) {
      auto config = runFlags.resolve();
      if (!config && config.status().code() != ErrorCode::kInvalidInput)
        fuzz::contractBroken("a flag refused with another code than invalid input");
      if (config) (void)cli::configToToml(config.value());
    }
    if (exp->parsed()) (void)cli::exportOptionsFromFlags(exportFlags);
  } catch (const std::exception& e) {
    fuzz::contractBroken(std::string("exception: ") + e.what());
  }
  return 0;
}
