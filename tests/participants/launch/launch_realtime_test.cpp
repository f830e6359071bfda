// Real time through grapple-launch: wang7dof-20 and -50 at --realtime 1 on cyclonedds, three runs
// in a row each, within the same bounds as lockstep (mission_checks.hpp). Run alone (RUN_SERIAL):
// a real-time run shares the machine with nothing else of the suite, as a user's would.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "mission_checks.hpp"

using namespace mission_checks;

// Real time at x1 (cyclonedds): the same outcome and bounds as lockstep, three runs in a row
// for each scenario. Tolerances for real time (docs/controller.md): the same bounds; the
// digest is not compared (commands land at wall-clock dependent steps).
TEST(MissionRealtime, Wang7dofStabilizedAtRealTimeThreeRunsInARow) {
  for (const char* sc : {"wang7dof-20", "wang7dof-50"}) {
    for (int run = 0; run < 3; ++run) {
      const Launched l = launch(sc, std::string(sc) + "-rt" + std::to_string(run), "--dds cyclonedds --realtime 1");
      std::printf("[grapple-launch %s --realtime 1, run %d] %s\n", sc, run + 1, l.summary.dump().c_str());
      ASSERT_EQ(l.rc, 0) << l.summary.dump() << "\n" << l.err;
      expectBounds(l, Bounds{}, 0.01, /*lockstep=*/false);
      if (!HasFailure()) std::remove(l.log.c_str());
    }
  }
}
