// Whole missions through grapple-launch (the README's main job), as a user runs them: every
// shipped mission scenario in lockstep on cyclonedds, fastdds and mixed vendors, and Zhang's
// capture study ending CAPTURED; each also in one process without DDS (grapple-analyze
// mission), with the same digest and figures. The checks (summary and log, issue 10's bounds) are in
// mission_checks.hpp.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <string>

#include "mission_checks.hpp"

using namespace mission_checks;

namespace {

struct Case {
  const char* scenario;
  Bounds bounds;
};

class Mission : public ::testing::TestWithParam<Case> {};

}  // namespace

// One scenario on cyclonedds, fastdds and mixed vendors (plant and logger on Fast DDS, the rest
// on Cyclone): within the bounds each time, and one digest for all three.
TEST_P(Mission, StabilizedWithinThePapersBoundsOnEveryVendorPairing) {
  const Case& c = GetParam();
  const double period = 0.01;  // control.rate_hz 100 in every shipped 7-DOF scenario
  std::map<std::string, Launched> runs;
  for (const auto& [tag, flags] : std::map<std::string, std::string>{
           {"cyc", "--dds cyclonedds"}, {"fast", "--dds fastdds"},
           {"mix", "--dds cyclonedds --dds-of plant=fastdds,logger=fastdds"}}) {
    const Launched l = launch(c.scenario, std::string(c.scenario) + "-" + tag, flags);
    std::printf("[grapple-launch %s, %s] %s\n", c.scenario, flags.c_str(), l.summary.dump().c_str());
    ASSERT_EQ(l.rc, 0) << l.summary.dump() << "\n" << l.err;
    expectBounds(l, c.bounds, period);
    runs[tag] = l;
  }
  EXPECT_EQ(runs["fast"].summary["dds"]["controller"], "fastdds");
  EXPECT_EQ(runs["mix"].summary["dds"]["plant"], "fastdds");
  EXPECT_EQ(runs["mix"].summary["dds"]["controller"], "cyclonedds");
  for (const char* tag : {"fast", "mix"}) {
    EXPECT_EQ(runs[tag].summary["state_digest"], runs["cyc"].summary["state_digest"]) << tag;
    EXPECT_EQ(runs[tag].summary["steps"], runs["cyc"].summary["steps"]) << tag;
  }
  expectInProcessAgrees(c.scenario, runs["cyc"].summary);
  if (!HasFailure())
    for (auto& [tag, l] : runs) std::remove(l.log.c_str());
}

INSTANTIATE_TEST_SUITE_P(
    Shipped, Mission,
    ::testing::Values(Case{"wang7dof-20", {}}, Case{"wang7dof-50", {}},
                      // Lower mass ratio: attitude tracking 1e-2 (detumble.md §5).
                      Case{"wang7dof-heavy", {.ee_att = 1e-2}}),
    [](const ::testing::TestParamInfo<Case>& i) {
      std::string n = i.param.scenario;
      for (char& ch : n)
        if (ch == '-') ch = '_';
      return n;
    });

// The scenarios flown above, five processes and one: every scenario shipped in scenarios/ (a
// new one fails this until it is flown here too).
TEST(MissionScenarios, EveryShippedScenarioIsFlownByTheseTests) {
  const std::set<std::string> flown = {"wang7dof-20", "wang7dof-50", "wang7dof-heavy", "zhang3dof",
                                       "zhang3dof-baseline", "zhang7dof", "zhang7dof-pose", "zhang7dof-baseline"};
  std::set<std::string> shipped;
  for (const auto& e : std::filesystem::directory_iterator(std::string(GRAPPLE_SOURCE_DIR) + "/scenarios"))
    if (e.path().extension() == ".yaml") shipped.insert(e.path().stem().string());
  EXPECT_EQ(shipped, flown);
}

// Zhang's capture study (capture.md §5, Table 4) as missions: no detumble phase, so each ends
// CAPTURED (a success, exit 0) with the plant's measured peak force within 10 % of the plan's
// prediction, and the optimized capture at least 55 % below the plain pseudo-inverse's
// (paper: 57.9 %).
TEST(MissionZhang3dof, CapturedAndTheOptimizationLowersThePeakForceAsInTable4) {
  std::map<std::string, nlohmann::json> s;
  for (const char* sc : {"zhang3dof", "zhang3dof-baseline"}) {
    const Launched l = launch(sc, sc, "--dds cyclonedds");
    std::printf("[grapple-launch %s] %s\n", sc, l.summary.dump().c_str());
    ASSERT_EQ(l.rc, 0) << l.summary.dump() << "\n" << l.err;
    EXPECT_EQ(l.summary["outcome"], "CAPTURED");
    EXPECT_EQ(l.summary["dds"].count("detumbler"), 0u) << "no detumble phase, no detumbler";
    expectContactAsPlanned(l.summary, 0.01);
    EXPECT_EQ(l.summary["samples_lost"], 0);
    // The run ends right after the latch: the episode's trace (published at the latch) is logged.
    expectContactTraces(l.log);
    expectInProcessAgrees(sc, l.summary);
    s[sc] = l.summary;
    std::remove(l.log.c_str());
  }
  const double opt = s["zhang3dof"]["measured_fmax_n"].get<double>();
  const double base = s["zhang3dof-baseline"]["measured_fmax_n"].get<double>();
  std::printf("peak force: optimized %.1f N, baseline %.1f N: %.1f %% lower (paper 57.9 %%)\n", opt, base,
              100.0 * (1.0 - opt / base));
  EXPECT_LE(opt, 0.45 * base);
}

// Both papers on Zhang's robot (issue 16): each Table 7 case flown by the five participants
// (capture.md §6, the reconstructed 7-DOF robot), then Wang's detumbling of the 200 kg target
// (torque limit 2 N m per axis and 20 % estimate offset, ours). Each touches at 157 s as fast
// as planned, its peak force within 10 % of the plan's prediction, and the position task lowers
// the measured peak force against the pose-task pseudo-inverse as the paper's does (67.0 %), the
// pose task a few per cent (4.8 %); each ends STABILIZED within the torque limit, the base
// settled below 1e-3 rad/s, the tracking bounds of the Wang missions, and the log agrees. The
// position case also on mixed vendors, with the same digest.
TEST(MissionZhang7dof, Table7CasesCapturedAsPlannedThenDetumbled) {
  std::map<std::string, nlohmann::json> s;
  Bounds b;
  b.torque_nm = 2.0 * 1.05;  // the scenarios' limit + the controller's stated margin
  for (const char* sc : {"zhang7dof", "zhang7dof-pose", "zhang7dof-baseline"}) {
    const Launched l = launch(sc, sc, "--dds cyclonedds");
    std::printf("[grapple-launch %s] %s\n", sc, l.summary.dump().c_str());
    ASSERT_EQ(l.rc, 0) << l.summary.dump() << "\n" << l.err;
    expectBounds(l, b, 0.01);
    EXPECT_NEAR(l.summary["capture_time_s"].get<double>(), 157.0, 0.01);  // no early touch on the way
    expectInProcessAgrees(sc, l.summary);
    s[sc] = l.summary;
    std::remove(l.log.c_str());
  }
  const double base = s["zhang7dof-baseline"]["measured_fmax_n"].get<double>();
  const double position = s["zhang7dof"]["measured_fmax_n"].get<double>();
  const double pose = s["zhang7dof-pose"]["measured_fmax_n"].get<double>();
  std::printf("peak force: baseline %.1f N, pose %.1f N (%.1f %% lower, paper 4.8 %%), position %.1f N (%.1f %% lower, "
              "paper 67.0 %%)\n", base, pose, 100.0 * (1.0 - pose / base), position, 100.0 * (1.0 - position / base));
  EXPECT_LE(position, 0.40 * base);
  EXPECT_NEAR(1.0 - pose / base, 0.048, 0.03);
  const Launched mixed = launch("zhang7dof", "zhang7dof-mixed", "--dds cyclonedds --dds-of plant=fastdds,logger=fastdds");
  ASSERT_EQ(mixed.rc, 0) << mixed.summary.dump() << "\n" << mixed.err;
  expectBounds(mixed, b, 0.01);
  EXPECT_EQ(mixed.summary["state_digest"], s["zhang7dof"]["state_digest"]) << "the vendors change nothing";
  std::remove(mixed.log.c_str());
}

