// Reproducibility across x86-64 hosts: the AVX2 clones of the planner's hot loops must give the
// same plans, bit for bit, as the baseline (SSE2) build of the same sources (simd_clones.hpp).
#include <gtest/gtest.h>

#include <string>

#include "grapple/test_support/run_command.hpp"

TEST(Reproducibility, SimdClonesGiveTheBaselineBuildsPlansBitForBit) {
  const grapple::test_support::CommandResult clones =
      grapple::test_support::runCommand(std::string(GRAPPLE_BIN_DIR) + "/grapple-detumble-repro");
  const grapple::test_support::CommandResult baseline =
      grapple::test_support::runCommand(std::string(GRAPPLE_BIN_DIR) + "/grapple-detumble-repro-baseline");
  ASSERT_EQ(clones.exit_code, 0) << clones.err;
  ASSERT_EQ(baseline.exit_code, 0) << baseline.err;
  ASSERT_GT(clones.out.size(), 1000u);
  EXPECT_EQ(clones.out, baseline.out);
}
