#include "cli/cli_common.h"

#include <iostream>

namespace rotpatch::cli {

GlobalOptions& globalOptions() {
  static GlobalOptions options;
  return options;
}

int reportFailure(const Status& status) {
  std::cerr << "rotpatch: " << status.message() << std::endl;
  switch (status.code()) {
    case ErrorCode::kOk:
      return kExitOk;
    case ErrorCode::kInvalidInput:
    case ErrorCode::kIo:
      return kExitBadInput;
    case ErrorCode::kInterrupted:
      return kExitInterrupted;
    default:
      return kExitFailure;
  }
}

void warn(const std::string& line) {
  if (!globalOptions().quiet) std::cerr << "rotpatch: warning: " << line << std::endl;
}

}  // namespace rotpatch::cli
