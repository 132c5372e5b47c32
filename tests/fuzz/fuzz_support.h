#pragma once
// Helpers of the libFuzzer targets: the input written to a file of this process (the readers
// under test take paths), and the rule that a reader answers with a Status, never an exception.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace rotpatch::fuzz {

/// A directory of this process under the system temp dir, created once and removed at exit.
inline const std::filesystem::path& scratchDir() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() /
             ("rotpatch_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratchDir(), ec);
    });
    return d;
  }();
  return dir;
}

/// Writes bytes to scratchDir()/name and returns the path.
inline std::string writeScratch(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = (scratchDir() / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

inline std::string writeScratch(const std::string& name, const std::string& text) {
  return writeScratch(name, reinterpret_cast<const uint8_t*>(text.data()), text.size());
}

/// Ends the process as a crash (libFuzzer records the input) when a loader broke its contract.
[[noreturn]] inline void contractBroken(const std::string& what) {
  std::fprintf(stderr, "contract broken: %s\n", what.c_str());
  std::abort();
}

}  // namespace rotpatch::fuzz
