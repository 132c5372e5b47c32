#include "geometry/post_process.h"

#include <gtest/gtest.h>

#include "examples/generators/c1_sweep.h"
#include "tests/support/c1_case.h"

namespace rotpatch {
namespace {

TEST(PostProcess, ExactC1AssemblyNeedsNoTransition) {
  for (bool closed : {false, true}) {
    SCOPED_TRACE(closed ? "ring" : "canopy");
    auto c = testing::makeC1Case(closed ? examples::c1Ring() : examples::c1Canopy(), 4000, 3, 5);
    TessellationOptions to;
    to.edgeLength = 0.02;
    auto counts = computeSideCounts(c.assembly, to);
    ASSERT_TRUE(counts.isOk()) << counts.status().message();
    auto grids = tessellate(c.assembly, counts.value());
    auto qm = postProcess(c.assembly, counts.value(), grids);
    ASSERT_TRUE(qm.isOk()) << qm.status().message();
    EXPECT_EQ(qm->numTransitionFaces(), 0);
    EXPECT_TRUE(qm->converged);
    int nf = 0;
    for (const auto& g : grids) nf += g.nu * g.nv;
    EXPECT_EQ(qm->numFaces(), nf);
  }
}

}  // namespace
}  // namespace rotpatch
