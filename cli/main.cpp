// rotpatch: free-form surface approximation by rotational patches, to fabrication output.

#include <iostream>

#include "cli/cli_common.h"
#include "cli/commands.h"

namespace rotpatch::cli {
int& exitCode() {
  static int code = kExitOk;
  return code;
}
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
  app.add_flag("-q,--quiet", globalOptions().quiet, "No progress or warnings on stderr");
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
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return e.get_exit_code() == 0 ? kExitOk : kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "rotpatch: internal error: " << e.what() << std::endl;
    return kExitFailure;
  }
  return exitCode();
}
