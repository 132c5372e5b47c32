// libFuzzer target: a FABDIR's parts.json and model.json (the input split at its first NUL
// byte; model.json "{}" when there is none) loaded and verified as `rotpatch verify` and
// `rotpatch export` do. Any answer is fine except a crash, a leak, undefined behaviour, an
// exception, or a failure whose message names neither file.

#include <cstdint>
#include <cstring>
#include <string>

#include "fabrication/fabrication_io.h"
#include "fabrication/verify.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace rotpatch;
  const auto* nul = static_cast<const uint8_t*>(std::memchr(data, 0, size));
  const size_t partsSize = nul ? static_cast<size_t>(nul - data) : size;
  fuzz::writeScratch("parts.json", data, partsSize);
  if (nul)
    fuzz::writeScratch("model.json", nul + 1, size - partsSize - 1);
  else
    fuzz::writeScratch("model.json", std::string("{}"));
  const std::string dir = fuzz::scratchDir().string();
  try {
    auto model = fabrication::loadFabrication(dir);
    if (!model) {
      const std::string& m = model.status().message();
      if (m.find("parts.json") == std::string::npos && m.find("model.json") == std::string::npos)
        fuzz::contractBroken("message without the file: " + m);
      return 0;
    }
    auto report = fabrication::verifyFabrication(dir);
    (void)report;
  } catch (const std::exception& e) {
    fuzz::contractBroken(std::string("exception: ") + e.what());
  }
  return 0;
}
