#pragma once
// Helpers shared by the test suites: temporary directories, running the CLI, ../shared.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace rotpatch::testing {

/// A fresh directory under the system temp dir, removed at scope exit.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("rotpatch_test_" + std::to_string(::getpid()) + "_" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }
  /// Names of the entries in the directory, sorted.
  std::vector<std::string> entries() const {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(path_)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  std::filesystem::path path_;
};

inline void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// What a command printed and how it ended.
struct CommandResult {
  int exitCode = -1;
  std::string out;
  std::string err;
};

/// Runs a shell command line, capturing stdout and stderr.
inline CommandResult runCommand(const std::string& commandLine, const std::string& workDir = "") {
  TempDir capture;
  std::string outFile = capture.file("stdout"), errFile = capture.file("stderr");
  std::string cmd = (workDir.empty() ? "" : "cd '" + workDir + "' && ") + commandLine + " >'" +
                    outFile + "' 2>'" + errFile + "'";
  int status = std::system(cmd.c_str());
  CommandResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readText(outFile);
  r.err = readText(errFile);
  return r;
}

/// The rotpatch executable built alongside the tests.
inline std::string cliPath() { return ROTPATCH_CLI; }

/// ../shared beside the repository, or "" when absent (tests that need it skip).
inline std::string sharedDir() {
  std::string d = ROTPATCH_SHARED_DIR;
  return std::filesystem::is_directory(d) ? d : std::string();
}

/// Number of lines in a string (a final line without newline counts).
inline int lineCount(const std::string& s) {
  if (s.empty()) return 0;
  int n = static_cast<int>(std::count(s.begin(), s.end(), '\n'));
  return s.back() == '\n' ? n : n + 1;
}

}  // namespace rotpatch::testing
