#pragma once
// Each subcommand registers itself on the application; its callback sets the exit code.

#include <CLI/CLI.hpp>

namespace rotpatch::cli {

/// The exit code set by the subcommand that ran.
int& exitCode();

void registerConfig(CLI::App& app);
void registerExample(CLI::App& app);
void registerFit(CLI::App& app);
void registerInfo(CLI::App& app);
void registerReport(CLI::App& app);
void registerRun(CLI::App& app);
void registerSegment(CLI::App& app);
void registerSweep(CLI::App& app);
void registerFabricate(CLI::App& app);
void registerVerify(CLI::App& app);
void registerExport(CLI::App& app);
void registerRemesh(CLI::App& app);

}  // namespace rotpatch::cli
