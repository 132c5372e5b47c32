// rotpatch verify FABDIR: re-checks every class member against its prototype under its recorded
// rigid motion, and every count; exit 0 when all hold, 1 otherwise (issue 5, item 6).

#include <iostream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "fabrication/verify.h"

namespace rotpatch::cli {

void registerVerify(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand(
      "verify",
      "Re-check FABDIR/parts.json: every member within the tolerance of its class prototype "
      "under its recorded rigid motion (det +1 unless mirrors were allowed), and every count. "
      "Prints each violation; exit 0 when all hold, 1 otherwise");
  cmd->add_option("fabdir", *dir, "Directory written by `rotpatch fabricate`")->required();
  cmd->callback([dir] {
    auto rep = fabrication::verifyFabrication(*dir);
    if (!rep) {
      exitCode() = reportFailure(rep.status());
      return;
    }
    for (const auto& v : rep->violations) std::cout << "violation: " << v.message << "\n";
    std::cout << (rep->ok() ? "ok: " : "FAILED: ") << rep->classesChecked << " classes, "
              << rep->membersChecked << " members checked, largest residual " << rep->maxResidualMm
              << " mm, " << rep->violations.size() << " violation(s)" << std::endl;
    exitCode() = rep->ok() ? kExitOk : kExitFailure;
  });
}

}  // namespace rotpatch::cli
