// libFuzzer target: a mesh file (OBJ, PLY, OFF or STL, by ROTPATCH_FUZZ_EXT) read, repaired,
// validated and normalised as `rotpatch info` and `run` do. Any answer is fine except a crash,
// a leak, undefined behaviour, an exception, or a failure without "<file>: " in its message.

#include <cstdint>
#include <string>

#include "geometry/input/input_surface.h"
#include "geometry/input/mesh_io.h"
#include "tests/fuzz/fuzz_support.h"

#ifndef ROTPATCH_FUZZ_EXT
#error "ROTPATCH_FUZZ_EXT (obj, ply, off or stl) must be defined"
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace rotpatch;
  const std::string path = fuzz::writeScratch("input." ROTPATCH_FUZZ_EXT, data, size);
  try {
    auto soup = geometry::readPolygonSoup(path);
    if (!soup) {
      if (soup.status().message().rfind(path + ": ", 0) != 0)
        fuzz::contractBroken("message without the file: " + soup.status().message());
      return 0;
    }
    auto surface = geometry::makeInputSurface(std::move(soup).value(), path);
    if (!surface && surface.status().message().find(path) == std::string::npos)
      fuzz::contractBroken("message without the file: " + surface.status().message());
  } catch (const std::exception& e) {
    fuzz::contractBroken(std::string("exception: ") + e.what());
  }
  return 0;
}
