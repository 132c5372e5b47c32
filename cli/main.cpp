// rotpatch: free-form surface approximation by rotational patches, to fabrication output.

#include <tbb/global_control.h>

#include <cstdlib>
#include <iostream>
#include <memory>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/help_format.h"
#include "geometry/core/version.h"

namespace rotpatch::cli {

int& exitCode() {
  static int code = kExitOk;
  return code;
}

namespace {

std::vector<std::string> commandNames(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    names.push_back(sub->get_name());
  return names;
}

// The command being parsed when the error came ("rotpatch" before any).
const CLI::App& currentCommand(CLI::App& app) {
  const auto parsed = app.get_subcommands();
  return parsed.empty() ? app : *parsed.back();
}

std::string commandLabel(const CLI::App& cmd) {
  return cmd.get_parent() ? "rotpatch " + cmd.get_name() : std::string("rotpatch");
}

// One line per argument that was not expected, with the closest option or command.
int reportExtras(CLI::App& app) {
  const CLI::App& cmd = currentCommand(app);
  const std::string label = commandLabel(cmd);
  const std::vector<std::string> names = optionNames(cmd);
  const auto extras = app.remaining();
  if (&cmd == &app && !extras.empty() && extras.front().rfind("-", 0) != 0) {
    std::cerr << "rotpatch: unknown command '" << extras.front() << "'"
              << didYouMean(extras.front(), commandNames(app)) << "; see 'rotpatch --help'"
              << std::endl;
    return kExitBadInput;
  }
  bool any = false;
  for (const std::string& arg : extras) {
    if (arg.size() > 1 && arg[0] == '-') {
      const std::string name = arg.substr(0, arg.find('='));
      std::cerr << label << ": unknown option " << name << didYouMean(name, names)
                << "; see '" << label << " --help'" << std::endl;
      any = true;
      break;
    }
  }
  if (!any) {
    const std::string arg = extras.empty() ? std::string() : extras.front();
    std::cerr << label << ": unexpected argument '" << arg << "'; see '" << label << " --help'"
              << std::endl;
  }
  return kExitBadInput;
}

int reportParseError(CLI::App& app, const CLI::ParseError& e) {
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) return reportExtras(app);
  const CLI::App& cmd = currentCommand(app);
  if (&cmd == &app && dynamic_cast<const CLI::RequiredError*>(&e)) {
    const auto rest = app.remaining();
    if (!rest.empty()) return reportExtras(app);
    std::cerr << "rotpatch: a command is required; see 'rotpatch --help'" << std::endl;
    return kExitBadInput;
  }
  const std::string label = commandLabel(cmd);
  std::cerr << label << ": " << e.what() << "; see '" << label << " --help'" << std::endl;
  return kExitBadInput;
}

}  // namespace

}  // namespace rotpatch::cli

int main(int argc, char** argv) {
  using namespace rotpatch::cli;
  CLI::App app{
      "rotpatch: approximates a free-form surface by untrimmed rotational patches, so that "
      "panels, nodes and beams repeat along each patch's arcs, and writes fabrication output.\n"
      "Distances of the method (delta_g, delta_b, eps-s, delta-s) are in normalised units: the "
      "longest bounding-box edge of the input is 1. Everything written out is in the input's "
      "units; fabrication files are in millimetres.",
      "rotpatch"};
  app.require_subcommand(1);
  // Global flags are accepted after the command too: what a command does not know falls
  // through to here.
  app.fallthrough();
  app.option_defaults()->always_capture_default();
  app.set_version_flag("--version", std::string("rotpatch ") + rotpatch::kVersion,
                       "Print the version and exit");
  GlobalOptions& global = globalOptions();
  app.add_flag("-q,--quiet", global.quiet, "No progress or warnings on stderr");
  app.add_flag("-v,--verbose", global.verbose,
               "Every warning as it comes (by default alike warnings are summarised)");
  app.add_option("--threads", global.threads, "Threads (0: all cores); results do not depend on it")
      ->check(CLI::Validator(
          [](std::string& value) -> std::string {
            char* end = nullptr;
            const long n = std::strtol(value.c_str(), &end, 10);
            if (value.empty() || *end != '\0' || n < 0 || n > 1024)
              return "must be a whole number from 0 to 1024, got " + value;
            return "";
          },
          "N"))
      ->default_str("");
  registerConfig(app);
  registerExample(app);
  registerFit(app);
  registerInfo(app);
  registerRun(app);
  registerSegment(app);
  registerReport(app);
  registerSweep(app);
  registerFabricate(app);
  registerVerify(app);
  registerExport(app);
  registerRemesh(app);
  arrangeHelp(app);
  std::unique_ptr<tbb::global_control> threadLimit;
  app.parse_complete_callback([&] {
    if (global.threads > 0)
      threadLimit = std::make_unique<tbb::global_control>(
          tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(global.threads));
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    flushWarnings();
    return reportParseError(app, e);
  } catch (const std::exception& e) {
    flushWarnings();
    std::cerr << "rotpatch: internal error: " << e.what() << std::endl;
    return kExitFailure;
  }
  flushWarnings();
  return exitCode();
}
