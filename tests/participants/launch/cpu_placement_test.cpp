// grapple-launch --cpus (participants/launch/cpu_placement.hpp): which CPU the step path claims,
// what the others get, how claims of launchers side by side exclude each other, and the errors.
// Each test claims in a lock directory of its own, so tests running side by side do not see
// each other's claims.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cpu_placement.hpp"

namespace gl = grapple::launch;

namespace {

class CpuPlacement : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("grapple-cpu-test-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    setenv("GRAPPLE_CPU_LOCK_DIR", dir_.c_str(), 1);
    allowed_ = gl::allowedCpus();
  }
  void TearDown() override {
    unsetenv("GRAPPLE_CPU_LOCK_DIR");
    std::filesystem::remove_all(dir_);
  }
  std::vector<int> othersThan(int cpu) const {
    std::vector<int> v;
    for (int c : allowed_)
      if (c != cpu) v.push_back(c);
    return v;
  }
  std::filesystem::path dir_;
  std::vector<int> allowed_;
};

std::string messageOf(const std::string& spec) {
  try {
    gl::CpuClaim c(spec);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST_F(CpuPlacement, AutoClaimsTheFirstFreeCpuAndGivesTheOthersTheRest) {
  ASSERT_FALSE(allowed_.empty());
  if (allowed_.size() < 2) GTEST_SKIP() << "one CPU: nothing to separate";
  gl::CpuClaim a("auto");
  EXPECT_EQ(a.placement().step_path, std::vector<int>{allowed_[0]});
  EXPECT_EQ(a.placement().off_path, othersThan(allowed_[0]));
  EXPECT_EQ(a.placement().note, "");
  // A second launcher on this host takes the next CPU; its off-path CPUs include the first's.
  gl::CpuClaim b("auto");
  EXPECT_EQ(b.placement().step_path, std::vector<int>{allowed_[1]});
  EXPECT_EQ(b.placement().off_path, othersThan(allowed_[1]));
  // Every CPU claimed: nothing pinned, and the placement says why.
  std::vector<std::unique_ptr<gl::CpuClaim>> rest;
  for (std::size_t i = 2; i < allowed_.size(); ++i) rest.push_back(std::make_unique<gl::CpuClaim>("auto"));
  gl::CpuClaim none("auto");
  EXPECT_TRUE(none.placement().step_path.empty());
  EXPECT_TRUE(none.placement().off_path.empty());
  EXPECT_NE(none.placement().note.find("is the step path of another grapple-launch: nothing pinned"), std::string::npos)
      << none.placement().note;
}

TEST_F(CpuPlacement, AClaimEndsWithItsLauncherEvenBySigkill) {
  if (allowed_.size() < 2) GTEST_SKIP() << "one CPU: nothing to claim";
  {
    gl::CpuClaim a("auto");
    ASSERT_EQ(a.placement().step_path, std::vector<int>{allowed_[0]});
  }
  gl::CpuClaim again("auto");  // released by the destructor
  EXPECT_EQ(again.placement().step_path, std::vector<int>{allowed_[0]});

  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    gl::CpuClaim held("auto");  // allowed_[1]: the parent holds allowed_[0]
    const char ok = held.placement().step_path == std::vector<int>{allowed_[1]} ? 'y' : 'n';
    (void)!write(ready[1], &ok, 1);
    pause();
    _exit(0);
  }
  char ok = 0;
  ASSERT_EQ(read(ready[0], &ok, 1), 1);
  EXPECT_EQ(ok, 'y');
  {
    gl::CpuClaim while_held("auto");
    if (allowed_.size() == 2) EXPECT_TRUE(while_held.placement().step_path.empty()) << "both CPUs are claimed";
    else EXPECT_EQ(while_held.placement().step_path, std::vector<int>{allowed_[2]});
  }
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  close(ready[0]);
  close(ready[1]);
  gl::CpuClaim after("auto");  // the killed launcher's CPU is free at once
  EXPECT_EQ(after.placement().step_path, std::vector<int>{allowed_[1]});
}

TEST_F(CpuPlacement, OffPinsNothingAndANumberIsUsedEvenWhenClaimed) {
  gl::CpuClaim off("off");
  EXPECT_TRUE(off.placement().step_path.empty());
  EXPECT_TRUE(off.placement().off_path.empty());
  EXPECT_EQ(off.placement().mode, "off");

  const int last = allowed_.back();
  gl::CpuClaim mine(std::to_string(last));
  EXPECT_EQ(mine.placement().step_path, std::vector<int>{last});
  EXPECT_EQ(mine.placement().off_path, othersThan(last));
  EXPECT_EQ(mine.placement().note, "");
  gl::CpuClaim shared(std::to_string(last));  // the user asked for it: used, and said
  EXPECT_EQ(shared.placement().step_path, std::vector<int>{last});
  EXPECT_EQ(shared.placement().note, "CPU " + std::to_string(last) + " is also the step path of another grapple-launch");
}

TEST_F(CpuPlacement, APartOfAMissionWithoutThePlantOrTheControllerPinsNothing) {
  for (const std::string& spec : std::vector<std::string>{"auto", std::to_string(allowed_.back())}) {
    gl::CpuClaim part(spec, false);
    EXPECT_TRUE(part.placement().step_path.empty()) << spec;
    EXPECT_TRUE(part.placement().off_path.empty()) << spec;
    EXPECT_EQ(part.placement().note, "neither the plant nor the controller runs here: nothing pinned") << spec;
  }
  if (allowed_.size() >= 2) {
    gl::CpuClaim whole("auto");  // nothing was claimed above
    EXPECT_EQ(whole.placement().step_path, std::vector<int>{allowed_[0]});
  }
  EXPECT_THROW(gl::CpuClaim("fast", false), std::invalid_argument);
}

TEST_F(CpuPlacement, ABadSpecIsRefusedNamingTheFlag) {
  EXPECT_EQ(messageOf("fast"), "--cpus: 'fast' is not auto, off or a CPU number");
  EXPECT_EQ(messageOf("1x"), "--cpus: '1x' is not auto, off or a CPU number");
  EXPECT_EQ(messageOf("-1"), "--cpus: '-1' is not auto, off or a CPU number");
  EXPECT_EQ(messageOf(""), "--cpus: '' is not auto, off or a CPU number");
  const int outside = allowed_.back() + 1;
  EXPECT_EQ(messageOf(std::to_string(outside)),
            "--cpus: CPU " + std::to_string(outside) + " is not one this launcher may run on (CPUs " +
                gl::cpuList(allowed_) + ")");
}

TEST(CpuList, WritesRanges) {
  EXPECT_EQ(gl::cpuList({}), "");
  EXPECT_EQ(gl::cpuList({3}), "3");
  EXPECT_EQ(gl::cpuList({0, 1}), "0-1");
  EXPECT_EQ(gl::cpuList({0, 1, 2, 5, 7, 8}), "0-2,5,7-8");
}
