// A mission over two hosts (issue 13, docs/distributed.md): two network namespaces joined by a
// veth pair stand for two machines; the plant and the logger run in one, the controller, capture
// planner and detumbler in the other, each side started by its own grapple-launch --only on the
// namespaces' addresses. Each namespace has its own loopback, so the two sides can only meet over
// the veth. The mission must reach STABILIZED with the state digest of the same scenario flown on
// one host, on every vendor pairing. Needs root (network namespaces): skipped with a message
// otherwise.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "grapple/test_support/child_process.hpp"
#include "grapple/test_support/run_command.hpp"
#include "grapple/test_support/test_ids.hpp"

namespace {

namespace ts = grapple::test_support;
using namespace std::chrono_literals;

const std::string kBin = GRAPPLE_BIN_DIR;
const std::string kScenario = std::string(GRAPPLE_SOURCE_DIR) + "/scenarios/wang7dof-20.yaml";

nlohmann::json lastJson(const std::string& out) {
  const std::size_t b = out.rfind("\n{");
  try {
    return nlohmann::json::parse(b == std::string::npos ? out : out.substr(b + 1));
  } catch (const nlohmann::json::exception&) {
    return nullptr;
  }
}

// The iproute2 `ip` program, or "" when this host has none.
std::string ipProgram() {
  const auto r = ts::runCommand("command -v ip");
  std::string path = r.out.substr(0, r.out.find('\n'));
  return r.exit_code == 0 && !path.empty() && path.front() == '/' ? path : std::string();
}

// Two namespaces "<tag>a" / "<tag>b" with a veth pair between them (10.<x>.<y>.1 / .2, /30),
// removed on destruction. `problem` says why they cannot be made here (skip), `failure` why they
// could not be made although they should have been.
struct TwoHosts {
  std::string a, b, if_a, if_b, addr_a, addr_b, problem, failure;
  explicit TwoHosts(const std::string& test) {
    if (geteuid() != 0) {
      problem = "needs root (network namespaces): not run";
      return;
    }
    if (ipProgram().empty()) {
      problem = "needs iproute2's ip (apt install iproute2): not run";
      return;
    }
    const int k = ts::testDomain(test, 0, 250);
    const std::string tag = "g" + std::to_string(getpid() % 100000) + "x" + std::to_string(k);
    a = tag + "a";
    b = tag + "b";
    if_a = tag + "va";  // interface names: at most 15 characters
    if_b = tag + "vb";
    const std::string net = "10.213." + std::to_string(k) + ".";
    addr_a = net + "1";
    addr_b = net + "2";
    const std::string script = "set -e; ip netns add " + a + "; ip netns add " + b + "; ip link add " + if_a +
                               " type veth peer name " + if_b + "; ip link set " + if_a + " netns " + a +
                               "; ip link set " + if_b + " netns " + b + "; ip -n " + a + " addr add " + addr_a +
                               "/30 dev " + if_a + "; ip -n " + b + " addr add " + addr_b + "/30 dev " + if_b +
                               "; for n in " + a + " " + b + "; do ip -n $n link set lo up; done; ip -n " + a +
                               " link set " + if_a + " up; ip -n " + b + " link set " + if_b + " up";
    const auto r = ts::runCommand(script);
    if (r.exit_code != 0) {
      // Root without the capability (a container): skip. Anything else is a failure to report.
      if (r.err.find("Operation not permitted") != std::string::npos) {
        problem = "root but not allowed to create network namespaces (" + r.err + "): not run";
      } else {
        failure = "could not create the network namespaces: " + r.err;
      }
    }
  }
  ~TwoHosts() {
    if (!a.empty()) ts::runCommand("ip netns del " + a + " 2>/dev/null; ip netns del " + b + " 2>/dev/null");
  }
};

struct Side {
  std::unique_ptr<ts::ChildProcess> launch;
  std::string out, err;
};

// grapple-launch --only `only` in namespace `ns` on `iface`, peers `peers` ("" = multicast).
std::unique_ptr<ts::ChildProcess> launchIn(const std::string& ns, const std::string& files, const std::string& only,
                                           const std::string& dds, const std::string& iface, const std::string& peers,
                                           const std::string& run_id, const std::string& domain, const std::string& log,
                                           bool summary_here = false) {
  std::vector<std::string> argv{ipProgram(), "netns", "exec", ns, kBin + "/grapple-launch", kScenario, "--only", only,
                                "--dds", dds, "--iface", iface, "--run-id", run_id, "--domain", domain, "--json",
                                "--log", log, "--wait-others", "60"};
  if (!peers.empty()) argv.insert(argv.end(), {"--peers", peers});
  if (summary_here) argv.push_back("--summary-here");
  return std::make_unique<ts::ChildProcess>(
      argv, ts::ChildOptions{.stdout_path = files + ".out", .stderr_path = files + ".err", .env = {}, .unset_env = {}});
}

struct Pairing {
  const char* name;
  const char* plant_side;  // vendor of the plant and the logger
  const char* other_side;  // vendor of the controller, capture planner and detumbler
  bool multicast;          // discovery by multicast instead of --peers
};

class Distributed : public ::testing::TestWithParam<Pairing> {};

TEST_P(Distributed, TwoHostsReachStabilizedWithTheSingleHostDigest) {
  const Pairing p = GetParam();
  const std::string test = std::string("dist-") + p.name;
  TwoHosts hosts(test);
  if (!hosts.problem.empty()) GTEST_SKIP() << hosts.problem;
  ASSERT_TRUE(hosts.failure.empty()) << hosts.failure;
  const std::string domain = std::to_string(ts::testDomain(test, 10, 200));
  const std::string files = "/tmp/grapple_dist_" + std::to_string(getpid()) + "_" + p.name;

  // The same scenario on one host (loopback), the same vendors per participant: the reference.
  const std::string solo_log = files + "_solo.sqlite";
  std::remove(solo_log.c_str());
  const auto solo = ts::runCommand(
      kBin + "/grapple-launch " + kScenario + " --json --domain " + domain + " --dds " + p.other_side + " --dds-of plant=" +
      p.plant_side + ",logger=" + p.plant_side + " --log " + solo_log + " --run-id " + ts::testRunId(test, "solo-"));
  ASSERT_EQ(solo.exit_code, 0) << solo.err;
  const nlohmann::json solo_j = lastJson(solo.out);
  ASSERT_TRUE(solo_j.is_object()) << solo.out;
  ASSERT_EQ(solo_j["outcome"], "STABILIZED");

  const std::string run_id = ts::testRunId(test, "dist-");
  const std::string log = files + "_split.sqlite";
  std::remove(log.c_str());
  const std::string peers_a = p.multicast ? "" : hosts.addr_b, peers_b = p.multicast ? "" : hosts.addr_a;
  // The other side first: its launcher waits for the plant's, which waits for it, then both start.
  auto b = launchIn(hosts.b, files + "_b", "controller,capture-planner,detumbler", p.other_side, hosts.if_b, peers_b,
                    run_id, domain, files + "_b_unused.sqlite");
  std::this_thread::sleep_for(500ms);
  auto a = launchIn(hosts.a, files + "_a", "plant,logger", p.plant_side, hosts.addr_a /* by address */, peers_a,
                    run_id, domain, log);
  const int code_a = a->waitOrKill(180s);
  const int code_b = b->waitOrKill(60s);
  const std::string report = "plant side:\n" + a->err() + "\nother side:\n" + b->err();
  EXPECT_EQ(code_a, 0) << report;
  EXPECT_EQ(code_b, 0) << report;

  const nlohmann::json ja = lastJson(a->out()), jb = lastJson(b->out());
  ASSERT_TRUE(ja.is_object()) << a->out() << report;
  ASSERT_TRUE(jb.is_object()) << b->out() << report;
  // The plant's launcher prints the mission summary, with the digest of the single-host run.
  EXPECT_EQ(ja["outcome"], "STABILIZED") << ja.dump(1);
  EXPECT_EQ(ja["state_digest"], solo_j["state_digest"]) << "split " << ja["state_digest"] << " solo "
                                                        << solo_j["state_digest"];
  EXPECT_EQ(ja["state_digest_source"], "plant");
  EXPECT_EQ(ja["samples_lost"], 0) << ts::runCommand("sqlite3 " + log + " 'select * from seq_gaps; select * from "
                                                    "topic_stats'").out
                                  << report;
  EXPECT_EQ(ja["foreign_commands"], 0);
  for (const char* n : {"plant", "logger"}) EXPECT_EQ(ja["dds"][n], p.plant_side) << n;
  for (const char* n : {"controller", "capture-planner", "detumbler"}) {
    EXPECT_EQ(ja["dds"][n], p.other_side) << n << ": as announced on the bus";
    EXPECT_TRUE(ja["elsewhere"].contains(n)) << ja.dump(1);
  }
  // The measured bounds come from the log of the plant's side, as on one host.
  EXPECT_EQ(ja["measured_fmax_n"], solo_j["measured_fmax_n"]);
  EXPECT_EQ(ja["max_abs_ee_torque_nm"], solo_j["max_abs_ee_torque_nm"]);
  // The other side's launcher saw the same outcome and points at the plant's for the summary.
  EXPECT_EQ(jb["outcome"], "STABILIZED") << jb.dump(1);
  EXPECT_EQ(jb["here"], nlohmann::json({"detumbler", "capture-planner", "controller"}));
  EXPECT_NE(jb["summary"].get<std::string>().find("printed by the launcher of the plant"), std::string::npos);
  EXPECT_NE(b->err().find("plant is up on host"), std::string::npos) << b->err();
  for (const std::string& f : {solo_log, log, files + "_a.out", files + "_a.err", files + "_b.out", files + "_b.err"})
    std::remove(f.c_str());
}

// The logger away from the plant: the plant alone on one host, everything else on the other,
// whose launcher prints the mission summary too (--summary-here), its digest recomputed from the
// states its logger received. Both digests are the single-host run's.
TEST(DistributedParts, LoggerAwayFromThePlantAndTheSummaryHere) {
  const std::string test = "dist-logger-away";
  TwoHosts hosts(test);
  if (!hosts.problem.empty()) GTEST_SKIP() << hosts.problem;
  ASSERT_TRUE(hosts.failure.empty()) << hosts.failure;
  const std::string domain = std::to_string(ts::testDomain(test, 10, 200));
  const std::string files = "/tmp/grapple_dist_" + std::to_string(getpid()) + "_away";
  const std::string solo_log = files + "_solo.sqlite", log = files + "_split.sqlite";
  std::remove(solo_log.c_str());
  std::remove(log.c_str());
  const auto solo = ts::runCommand(kBin + "/grapple-launch " + kScenario + " --json --domain " + domain + " --log " +
                                   solo_log + " --run-id " + ts::testRunId(test, "solo-"));
  ASSERT_EQ(solo.exit_code, 0) << solo.err;
  const nlohmann::json solo_j = lastJson(solo.out);
  const std::string run_id = ts::testRunId(test, "dist-");
  auto b = launchIn(hosts.b, files + "_b", "logger,controller,capture-planner,detumbler", "cyclonedds", hosts.if_b,
                    hosts.addr_a, run_id, domain, log, true);
  auto a = launchIn(hosts.a, files + "_a", "plant", "cyclonedds", hosts.if_a, hosts.addr_b, run_id, domain,
                    files + "_a_unused.sqlite");
  const int code_a = a->waitOrKill(180s), code_b = b->waitOrKill(60s);
  const std::string report = "plant side:\n" + a->err() + "\nother side:\n" + b->err();
  EXPECT_EQ(code_a, 0) << report;
  EXPECT_EQ(code_b, 0) << report;
  const nlohmann::json ja = lastJson(a->out()), jb = lastJson(b->out());
  ASSERT_TRUE(ja.is_object() && jb.is_object()) << report;
  EXPECT_EQ(ja["outcome"], "STABILIZED");
  EXPECT_EQ(ja["state_digest"], solo_j["state_digest"]);
  EXPECT_EQ(jb["outcome"], "STABILIZED") << jb.dump(1);
  EXPECT_EQ(jb["state_digest"], solo_j["state_digest"]) << "recomputed from the log on the logger's host";
  EXPECT_EQ(jb["state_digest_source"], "log");
  EXPECT_EQ(jb["samples_lost"], 0) << ts::runCommand("sqlite3 " + log + " 'select * from topic_stats'").out << report;
  EXPECT_EQ(jb["measured_fmax_n"], solo_j["measured_fmax_n"]);
  EXPECT_EQ(jb["max_abs_ee_torque_nm"], solo_j["max_abs_ee_torque_nm"]);
  EXPECT_EQ(jb["elsewhere"]["plant"]["dds"], "cyclonedds");
  for (const std::string& f : {solo_log, log, files + "_a.out", files + "_a.err", files + "_b.out", files + "_b.err"})
    std::remove(f.c_str());
}

INSTANTIATE_TEST_SUITE_P(
    VendorPairings, Distributed,
    ::testing::Values(Pairing{"cyclone", "cyclonedds", "cyclonedds", false},
                      Pairing{"fastdds", "fastdds", "fastdds", false},
                      Pairing{"plantFastdds", "fastdds", "cyclonedds", false},
                      Pairing{"plantCyclone", "cyclonedds", "fastdds", false},
                      Pairing{"multicastMixed", "cyclonedds", "fastdds", true}),
    [](const ::testing::TestParamInfo<Pairing>& i) { return std::string(i.param.name); });

}  // namespace
