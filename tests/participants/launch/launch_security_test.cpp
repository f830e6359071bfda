// DDS Security as a user runs it (docs/security.md), with the files scripts/make-security.sh
// writes into a temporary folder:
//  * a secured wang7dof-20 mission through grapple-launch --secure reaches STABILIZED on each
//    vendor and mixed (a Cyclone plant, Fast DDS for the rest: the one direction that works), with
//    the state digest and figures of the unsecured computation (grapple-analyze mission);
//  * strangers cannot touch a secured plant: an unauthenticated grapple-monitor list sees none of
//    its topics (while an authenticated one does), an unauthenticated command source receives no
//    state, and a valid identity without permission to publish grapple/actuator_command (`guest`)
//    has its command writer refused; the same command source as `controller` then flies it;
//  * bad --secure input is one line naming the flag, the identity and the file.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <chrono>
#include <filesystem>
#include <ostream>
#include <regex>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "grapple/test_support/child_process.hpp"
#include "grapple/test_support/run_command.hpp"
#include "grapple/test_support/security_files.hpp"
#include "grapple/test_support/test_ids.hpp"
#include "mission_checks.hpp"

namespace {

namespace fs = std::filesystem;
using grapple::test_support::ChildProcess;
using grapple::test_support::runCommand;
using namespace std::chrono_literals;
using namespace mission_checks;

class SecureRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    files_ = std::make_unique<grapple::test_support::SecurityFiles>("grapple_launch_security_");
    ASSERT_EQ(files_->error, "");
    root_ = files_->root;
    dir_ = files_->dir;
  }
  static void TearDownTestSuite() { files_.reset(); }
  static grapple::test_support::ChildOptions logs(const std::string& tag) {
    const std::string base = root_ + "/" + tag;
    return {.stdout_path = base + ".out", .stderr_path = base + ".err", .env = {}, .unset_env = {}};
  }
  static std::unique_ptr<grapple::test_support::SecurityFiles> files_;
  static std::string root_, dir_;
};
std::unique_ptr<grapple::test_support::SecurityFiles> SecureRun::files_;
std::string SecureRun::root_, SecureRun::dir_;

struct MissionCase {
  const char* tag;
  const char* flags;
  const char* plant_vendor;
};
void PrintTo(const MissionCase& c, std::ostream* os) { *os << c.flags; }
class SecureMission : public SecureRun, public ::testing::WithParamInterface<MissionCase> {};
class SecurePlant : public SecureRun, public ::testing::WithParamInterface<std::string> {};

TEST_P(SecureMission, Wang7dof20ReachesStabilizedWithTheUnsecuredDigest) {
  const MissionCase& c = GetParam();
  const Launched l = launch("wang7dof-20", std::string("secure-") + c.tag, std::string(c.flags) + " --secure " + dir_);
  std::printf("[grapple-launch wang7dof-20 --secure, %s] %s\n", c.flags, l.summary.dump().c_str());
  ASSERT_EQ(l.rc, 0) << l.summary.dump() << "\n" << l.err;
  EXPECT_EQ(l.summary["outcome"], "STABILIZED");
  EXPECT_EQ(l.summary["dds"]["plant"], c.plant_vendor);
  EXPECT_EQ(l.summary["samples_lost"], 0);
  EXPECT_EQ(l.summary["foreign_commands"], 0);
  // The same mission as without security: lockstep digests are deterministic, and the in-process
  // run (no DDS at all) is the unsecured reference.
  expectInProcessAgrees("wang7dof-20", l.summary);
  if (!HasFailure()) std::remove(l.log.c_str());
}

// Mixed vendors work in one direction only (docs/security.md): Fast DDS 2.9.1 starts every
// handshake with DH-MODP, whose public key Cyclone 0.10.2 cannot parse; the participant whose
// certificate subject hashes lower starts the handshake, and with make-security.sh's subjects
// that is always the plant. So a Cyclone plant with Fast DDS for the rest works; a Fast DDS plant
// with Cyclone for the rest does not (not tested: it cannot pass).
INSTANTIATE_TEST_SUITE_P(Vendors, SecureMission,
                         ::testing::Values(MissionCase{"cyclonedds", "--dds cyclonedds", "cyclonedds"},
                                           MissionCase{"fastdds", "--dds fastdds", "fastdds"},
                                           MissionCase{"mixed", "--dds fastdds --dds-of plant=cyclonedds",
                                                       "cyclonedds"}),
                         [](const ::testing::TestParamInfo<MissionCase>& i) { return std::string(i.param.tag); });

TEST_P(SecurePlant, StrangersCannotSeeOrCommandIt) {
  const std::string v = GetParam();
  const std::string domain = std::to_string(grapple::test_support::testDomain("secure-plant" + v, 10, 200));
  const std::string run = grapple::test_support::testRunId("plant-" + v, "secure-");
  const std::string kScenario = scenarioFile("wang7dof-20");
  // The plant waits for one state reader, then for each step's command (step 0 re-sent until one
  // comes), up to 30 s.
  ChildProcess plant({kBin + "/grapple-plant", "--scenario", kScenario, "--dds", v, "--domain", domain, "--run-id",
                      run, "--wait-s", "30", "--end-time", "1", "--json", "--secure", dir_},
                     logs("plant_" + v));
  ASSERT_TRUE(plant.started());

  // Discovery: an authenticated monitor sees the plant's topics; an unauthenticated one, at the
  // same time on the same domain, none.
  // Both look at this run only: another checkout's tests may fly an unsecured mission on the same
  // domain number at the same time (the likely cause of one failure of the unfiltered list under
  // ctest -j2, output not kept; 10 unfiltered lists against a secured plant on a free domain saw
  // nothing). A handshake slowed
  // by a loaded machine gets up to three windows; the unauthenticated monitor must see nothing
  // of the run in any of them.
  const std::string monitor = kBin + "/grapple-monitor --dds " + v + " --domain " + domain + " --timeout 4";
  grapple::test_support::CommandResult open, secured;
  for (int attempt = 0; attempt < 3; ++attempt) {
    std::thread t([&] { open = runCommand(monitor + " list --run-id " + run); });
    secured = runCommand(monitor + " --secure " + dir_ + " list --run-id " + run);
    t.join();
    EXPECT_EQ(open.exit_code, 2) << open.out;
    EXPECT_EQ(open.out.find("grapple/"), std::string::npos) << open.out;
    EXPECT_NE(open.err.find("no topics seen on domain " + domain + " run id '" + run + "'"), std::string::npos)
        << open.err;
    if (secured.out.find("grapple/step_state") != std::string::npos) break;
  }
  EXPECT_EQ(secured.exit_code, 0) << secured.err;
  EXPECT_NE(secured.out.find("grapple/step_state"), std::string::npos) << secured.out << secured.err;

  const std::vector<std::string> commander = {kBin + "/grapple-test-zero-commander", "--dds", v, "--domain", domain,
                                              "--run-id", run};
  // Unauthenticated: never matched, so not one state in 2 s.
  auto args = commander;
  args.insert(args.end(), {"--idle-s", "2"});
  const auto stranger = runCommand(fmt::format("{}", fmt::join(args, " ")));
  EXPECT_EQ(stranger.exit_code, 0) << stranger.err;
  EXPECT_EQ(stranger.out.rfind("states 0 answered 0 ", 0), 0u) << stranger.out;

  // Authenticated, allowed to subscribe, not to publish commands: its command writer is refused
  // where it is created (it never exists on the bus, so the plant has nothing to take).
  args = commander;
  args.insert(args.end(), {"--idle-s", "2", "--secure", dir_, "--identity", "guest"});
  const auto guest = runCommand(fmt::format("{}", fmt::join(args, " ")));
  EXPECT_EQ(guest.exit_code, 1) << guest.out;
  EXPECT_NE(guest.err.find("writer grapple/actuator_command (" + v + ", domain " + domain + ", partition '" + run +
                           "'): refused by DDS security: identity 'guest' (" + dir_ +
                           "/guest/permissions.p7s) may not publish this topic"),
            std::string::npos)
      << guest.err;
  EXPECT_TRUE(plant.running()) << "the plant is still waiting for its first command: " << plant.err();

  // The control: the same command source as the controller flies the plant to its end time (a
  // slow handshake under load gets 20 s for the first state).
  args = commander;
  args.insert(args.end(), {"--start-s", "20", "--idle-s", "1", "--secure", dir_});
  const auto controller = runCommand(fmt::format("{}", fmt::join(args, " ")));
  EXPECT_EQ(controller.exit_code, 0) << controller.err;
  EXPECT_NE(controller.out.find(" answered 101 "), std::string::npos) << controller.out;
  ASSERT_EQ(plant.waitOrKill(30s), 0) << plant.err();
  const std::string out = plant.out();
  EXPECT_NE(out.find("\"steps\":101"), std::string::npos) << out;
  EXPECT_NE(out.find("\"foreign_commands\":0"), std::string::npos) << out;
}

INSTANTIATE_TEST_SUITE_P(Vendors, SecurePlant, ::testing::Values("cyclonedds", "fastdds"),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

TEST_F(SecureRun, BadSecureInputIsOneLineNamingFlagIdentityAndFile) {
  const std::string scenario = scenarioFile("wang7dof-20");
  auto r = runCommand(kBin + "/grapple-launch " + scenario + " --secure " + root_ + "/none");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "grapple-launch: --secure: " + root_ + "/none: no such directory (scripts/make-security.sh DIR "
                   "writes them)\n");
  r = runCommand(kBin + "/grapple-plant --scenario " + scenario + " --secure " + root_ + "/none");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--secure: " + root_ + "/none: no such directory"), std::string::npos) << r.err;
  // A folder without one participant's identity: the launcher names it before starting anything.
  fs::copy(dir_, root_ + "/partial", fs::copy_options::recursive);
  fs::remove_all(root_ + "/partial/detumbler");
  const auto t0 = std::chrono::steady_clock::now();
  r = runCommand(kBin + "/grapple-launch " + scenario + " --domain 231 --secure " + root_ + "/partial");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "grapple-launch: error: --secure " + root_ + "/partial: no identity 'detumbler' (no folder " +
                       root_ + "/partial/detumbler; scripts/make-security.sh DIR writes them per participant)\n");
  r = runCommand(kBin + "/grapple-monitor --domain 231 --secure " + dir_ + " --identity nobody list");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.err.find("no identity 'nobody' (no folder " + dir_ + "/nobody"), std::string::npos) << r.err;
  r = runCommand(kBin + "/grapple-monitor --domain 231 --identity monitor list");
  EXPECT_EQ(r.exit_code, 1);  // the monitor's usage code (monitor/cli.hpp kExitUsage)
  EXPECT_NE(r.err.find("--identity requires --secure"), std::string::npos) << r.err;
  // --print-dds-config shows the security part for the launcher's participants.
  r = runCommand(kBin + "/grapple-launch " + scenario + " --dds fastdds --secure " + dir_ + " --print-dds-config");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("<value>file://" + dir_ + "/launch/cert.pem</value>"), std::string::npos) << r.out;
}

}  // namespace
