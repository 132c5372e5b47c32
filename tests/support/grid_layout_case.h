#pragma once
// Quad layouts by construction for the tests (examples/generators/grid_layout.h).

#include <gtest/gtest.h>

#include "examples/generators/grid_layout.h"

namespace rotpatch::testing {

using GridLayoutCase = examples::GridLayoutCase;

/// f on nu x nv cells, split at uSplits (lower half; uSplitsTop in the upper half) and vSplits.
inline GridLayoutCase makeGridLayoutCase(const examples::SurfaceFn& f, int nu, int nv,
                                         std::vector<int> uSplits, std::vector<int> vSplits,
                                         std::vector<int> uSplitsTop = {}, unsigned seed = 1) {
  examples::GridLayoutSpec spec;
  spec.nu = nu;
  spec.nv = nv;
  spec.uSplits = std::move(uSplits);
  spec.vSplits = std::move(vSplits);
  spec.uSplitsTop = std::move(uSplitsTop);
  spec.seed = seed;
  auto c = examples::makeGridLayoutCase(f, spec);
  EXPECT_TRUE(c.isOk()) << c.status().message();
  return c.isOk() ? std::move(c.value()) : GridLayoutCase{};
}

}  // namespace rotpatch::testing
