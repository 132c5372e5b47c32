#pragma once
// `rotpatch COMMAND --help` as git's reads: the options grouped (Essential, Fabrication, Export,
// Expert), each with its default, and the global flags in the footer.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace rotpatch::cli {

/// The help groups, in the order printed.
const std::vector<std::string>& helpGroups();

/// The group of an option of `command` ("run", "fabricate", ...), by its long name ("--eps-s").
std::string helpGroupOf(const std::string& command, const std::string& option);

/// Puts every option of every subcommand of `app` in its group, gives the options of the run
/// configuration their defaults (from RunConfig) where they have none, and installs the
/// formatter that prints the groups in order with the defaults.
void arrangeHelp(CLI::App& app);

/// Every name of every option of `cmd` ("--eps-s", "-q", ...), and of its parents' options
/// (the global flags).
std::vector<std::string> optionNames(const CLI::App& cmd);

}  // namespace rotpatch::cli
