// Monte Carlo campaigns (issue 17, docs/campaigns.md): the campaign file's errors name file, line
// and key; run i's values come from (seed, i) alone; the dispersed scenario holds them; bounds,
// the Wilson interval and percentiles; and grapple-campaign as a user runs it: a campaign, its
// resume after runs went missing and after Ctrl-C, a run alone, and runs as whole five-process
// missions with the one-process digest.
#include <gtest/gtest.h>
#include <signal.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "campaign.hpp"
#include "grapple/scenario/scenario.hpp"
#include "grapple/test_support/child_process.hpp"
#include "grapple/test_support/cli_output.hpp"
#include "grapple/test_support/run_command.hpp"
#include "store.hpp"

namespace {

namespace fs = std::filesystem;
namespace gc = grapple::campaign;
using grapple::test_support::runCommand;
using nlohmann::json;
using namespace std::chrono_literals;

const std::string kBin = GRAPPLE_BIN_DIR;
const std::string kScenarios = std::string(GRAPPLE_SOURCE_DIR) + "/scenarios";

fs::path tmp() {
  static const fs::path d = grapple::test_support::processTempDir("grapple_campaign_test");
  return d;
}

// A campaign file in the test's folder, on the shipped wang7dof-20 scenario.
std::string writeCampaign(const std::string& name, const std::string& body) {
  const fs::path p = tmp() / (name + ".yaml");
  std::ofstream(p) << "scenario: " << kScenarios << "/wang7dof-20.yaml\n" << body;
  return p.string();
}

const char* kDispersions =
    "dispersions:\n"
    "  estimate.offset: {uniform: [0.1, 0.3]}\n"
    "  target.euler_rates_rad_s[0]: {normal: {mean: -0.06, sd: 0.003, min: -0.066, max: -0.054}}\n"
    "  contact.restitution: {values: [0.8, 0.9, 1.0]}\n";

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string messageOf(const std::string& path) {
  try {
    gc::loadCampaign(path);
  } catch (const gc::CampaignError& e) {
    return e.what();
  }
  return "(loaded)";
}

std::map<long long, std::string> digests(const std::string& db) {
  std::map<long long, std::string> out;
  const auto r = runCommand("sqlite3 " + db + " \"select run, json_extract(summary, '$.state_digest') from runs\"");
  std::istringstream in(r.out);
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t bar = line.find('|');
    if (bar != std::string::npos) out[std::stoll(line.substr(0, bar))] = line.substr(bar + 1);
  }
  return out;
}

// What of a store does not depend on the machine's timing: per run its outcome, pass, broken
// bounds, exit code, the summary without wall and compute times (the state digest among the
// rest), its values and every summary key but those times; paths relative to the store's folder.
std::string deterministicContent(const fs::path& out) {
  const std::string db = (out / "campaign.sqlite").string();
  const std::string q =
      "select r.run, r.outcome, r.passed, r.broken, r.exit_code, replace(r.scenario, '" + out.string() + "', ''), "
      "json_remove(r.summary, '$.wall_time_s', '$.compute_s', '$.scenario'), "
      "(select group_concat(key || '=' || text, ',') from run_values v where v.run = r.run), "
      "(select group_concat(key || '=' || quote(value), ',') from (select * from run_summary s where s.run = r.run and "
      "s.key not like 'compute_s.%' and s.key <> 'wall_time_s' order by key)) from runs r order by r.run";
  return runCommand("sqlite3 " + db + " \"" + q + "\"").out;
}

// A summary without what depends on the machine's timing.
json timeless(json s) {
  s.erase("wall_time_s");
  s.erase("compute_s");
  return s;
}

}  // namespace

// Every mistake in a campaign file is one error naming the file, the line and the key.
TEST(CampaignFile, ErrorsNameFileLineAndKey) {
  struct Case {
    std::string body, names;
  };
  for (const Case& c : {
           Case{"runs: 4\nseed: 1\nspeed: 3\n", ":4: speed: unknown key"},
           Case{"seed: 1\n", "runs: missing required key"},
           Case{"runs: 0\nseed: 1\n", ":2: runs: 0 is not a whole number"},
           Case{"runs: 4\nseed: -1\n", ":3: seed:"},
           Case{"runs: 4\nseed: 1\ndispersions:\n  estimate.ofset: {uniform: [0, 1]}\n",
                ":5: estimate.ofset: the scenario " + kScenarios + "/wang7dof-20.yaml has no key 'estimate.ofset'"},
           Case{"runs: 4\nseed: 1\ndispersions:\n  target.euler_rates_rad_s[3]: {uniform: [0, 1]}\n",
                "target.euler_rates_rad_s[3]: target.euler_rates_rad_s in"},
           Case{"runs: 4\nseed: 1\ndispersions:\n  target.euler_rates_rad_s: {uniform: [0, 1]}\n", "is not a scalar"},
           Case{"runs: 4\nseed: 1\ndispersions:\n  estimate.offset: {gauss: [0, 1]}\n", "unknown dispersion 'gauss'"},
           Case{"runs: 4\nseed: 1\ndispersions:\n  estimate.offset: {uniform: [1, 0]}\n", "estimate.offset.uniform: lo 1 > hi 0"},
           Case{"runs: 4\nseed: 1\ndispersions:\n  estimate.offset: {normal: {mean: 0.2, sd: x}}\n",
                "estimate.offset.normal.sd: 'x' is not a number"},
           Case{"runs: 4\nseed: 1\npass:\n  max_torque: {max: 1}\n", ":5: pass.max_torque: not a summary key"},
           Case{"runs: 4\nseed: 1\npass:\n  outcome: DONE\n", "pass.outcome: 'DONE' is not an outcome"},
           Case{"runs: 4\nseed: 1\npass:\n  measured_fmax_n: {below: 1}\n", "pass.measured_fmax_n.below: unknown (min, max)"},
           Case{"runs: [4\n", "not YAML"}}) {
    const std::string path = writeCampaign("bad", c.body);
    const std::string m = messageOf(path);
    EXPECT_NE(m.find(path + ":"), std::string::npos) << "names the file: " << m;
    EXPECT_NE(m.find(c.names), std::string::npos) << c.body << "\n-> " << m;
  }
  EXPECT_NE(messageOf((tmp() / "absent.yaml").string()).find("absent.yaml: cannot read"), std::string::npos);
  const std::string no_scenario = (tmp() / "noscenario.yaml").string();
  std::ofstream(no_scenario) << "scenario: nowhere.yaml\nruns: 1\nseed: 1\n";
  EXPECT_NE(messageOf(no_scenario).find(":1: scenario: "), std::string::npos) << messageOf(no_scenario);
}

// Run i's values depend on (seed, i) only: the same twice, whatever the number of runs, and a key
// added leaves the others' values as they were; each within its dispersion.
TEST(CampaignValues, ComeFromSeedAndRunAlone) {
  const gc::Campaign a = gc::loadCampaign(writeCampaign("a", std::string("runs: 10\nseed: 7\n") + kDispersions));
  const gc::Campaign more = gc::loadCampaign(writeCampaign("more", std::string("runs: 5000\nseed: 7\n") + kDispersions +
                                                                      "  capture.approach_speed_m_s: {uniform: [0.04, 0.06]}\n"));
  const gc::Campaign other = gc::loadCampaign(writeCampaign("other", std::string("runs: 10\nseed: 8\n") + kDispersions));
  for (std::uint64_t i = 0; i < 10; ++i) {
    const auto v = gc::sampleRun(a, i);
    const auto w = gc::sampleRun(more, i);
    ASSERT_EQ(v.size(), 3u);
    ASSERT_EQ(w.size(), 4u);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(v[k].text, gc::sampleRun(a, i)[k].text) << "the same run twice";
      EXPECT_EQ(v[k].text, w[k].text) << "run " << i << " " << v[k].key << ": another run count, another key";
    }
    EXPECT_NE(v[0].text, gc::sampleRun(other, i)[0].text) << "another seed, other values";
    EXPECT_NE(v[0].text, gc::sampleRun(a, (i + 1) % 10)[0].text) << "another run, other values";
  }
  // Over many runs: uniform covers its interval, the normal is clipped and centred, the values
  // are all drawn.
  double sum = 0, lo = 1, hi = 0;
  std::map<std::string, int> seen;
  for (std::uint64_t i = 0; i < more.runs; ++i) {
    const auto v = gc::sampleRun(more, i);
    lo = std::min(lo, *v[0].number);
    hi = std::max(hi, *v[0].number);
    EXPECT_GE(*v[1].number, -0.066);
    EXPECT_LE(*v[1].number, -0.054);
    sum += *v[1].number;
    ++seen[v[2].text];
  }
  EXPECT_GE(lo, 0.1);
  EXPECT_LT(hi, 0.3);
  EXPECT_LT(lo, 0.1 + 0.001);
  EXPECT_GT(hi, 0.3 - 0.001);
  EXPECT_NEAR(sum / static_cast<double>(more.runs), -0.06, 4 * 0.003 / std::sqrt(5000.0));
  EXPECT_EQ(seen.size(), 3u);
  for (const auto& [value, n] : seen) EXPECT_NEAR(n, 5000 / 3, 150) << value;
}

// The dispersed scenario is the base one with the run's values in place, and it loads (its URDF
// found from anywhere).
TEST(CampaignValues, DispersedScenarioHoldsTheValuesAndLoads) {
  const gc::Campaign c = gc::loadCampaign(writeCampaign("d", std::string("runs: 3\nseed: 1\n") + kDispersions));
  const auto v = gc::sampleRun(c, 2);
  const fs::path dir = tmp() / "elsewhere";
  fs::create_directories(dir);
  std::ofstream(dir / "s.yaml") << gc::dispersedScenario(c, v);
  const grapple::scenario::Scenario sc = grapple::scenario::loadScenario((dir / "s.yaml").string());
  const YAML::Node y = YAML::LoadFile((dir / "s.yaml").string());
  EXPECT_EQ(y["estimate"]["offset"].as<double>(), *v[0].number);
  EXPECT_EQ(y["target"]["euler_rates_rad_s"][0].as<double>(), *v[1].number);
  EXPECT_EQ(y["target"]["euler_rates_rad_s"][1].as<double>(), 0.0) << "the other components stay";
  EXPECT_EQ(y["contact"]["restitution"].as<std::string>(), v[2].text);
  EXPECT_EQ(sc.contact.law.restitution, std::stod(v[2].text));
  EXPECT_EQ(y["detumble"]["pso"]["particles"].as<int>(), 10) << "the rest as in the base scenario";
}

TEST(CampaignBounds, BrokenBoundsNameKeyValueAndLimit) {
  const gc::Campaign c = gc::loadCampaign(writeCampaign(
      "b", "runs: 1\nseed: 1\npass:\n  outcome: [STABILIZED, CAPTURED]\n  max_abs_ee_torque_nm: {max: 0.6}\n"
           "  measured_fmax_n: {min: 100, max: 500}\n  capture_time_s: {max: 30}\n"));
  EXPECT_TRUE(gc::brokenBounds(c, json{{"outcome", "STABILIZED"}, {"max_abs_ee_torque_nm", {0.1, 0.2, 0.5}},
                                       {"measured_fmax_n", 400.0}, {"capture_time_s", 23.6}})
                  .empty());
  const auto b = gc::brokenBounds(c, json{{"outcome", "ABORTED"}, {"max_abs_ee_torque_nm", {0.1, 0.7, 0.5}},
                                          {"measured_fmax_n", 50.0}, {"capture_time_s", nullptr}});
  ASSERT_EQ(b.size(), 4u);
  EXPECT_EQ(b[0], "outcome ABORTED");
  EXPECT_EQ(b[1], "max_abs_ee_torque_nm[1] 0.7 > 0.6");
  EXPECT_EQ(b[2], "measured_fmax_n 50 < 100");
  EXPECT_EQ(b[3], "capture_time_s is null");
}

// Reference values of the Wilson score interval at 95 % (z = 1.96): 5 of 10 gives
// [0.2366, 0.7634], 100 of 100 gives [0.9630, 1] (e.g. Newcombe 1998, Table I method 3).
TEST(CampaignStatistics, WilsonIntervalAndPercentiles) {
  const auto [lo, hi] = gc::wilson95(5, 10);
  EXPECT_NEAR(lo, 0.2366, 5e-5);
  EXPECT_NEAR(hi, 0.7634, 5e-5);
  const auto [lo2, hi2] = gc::wilson95(100, 100);
  EXPECT_NEAR(lo2, 0.9630, 5e-5);
  EXPECT_DOUBLE_EQ(hi2, 1.0);
  const auto [lo3, hi3] = gc::wilson95(0, 20);
  EXPECT_DOUBLE_EQ(lo3, 0.0);
  EXPECT_NEAR(hi3, 0.1611, 5e-5);
  const std::vector<double> v = {5, 1, 4, 2, 3};
  EXPECT_EQ(gc::percentile(v, 0), 1);
  EXPECT_EQ(gc::percentile(v, 50), 3);
  EXPECT_EQ(gc::percentile(v, 100), 5);
  EXPECT_DOUBLE_EQ(gc::percentile(v, 95), 4.8);
}

// A campaign as a user runs it: every run recorded with its values and summary; run again, it
// refuses to overwrite; runs gone from the store are redone by --resume alone, with the digests
// they had; --only-run reproduces one; an interrupted campaign keeps its finished runs and
// --resume completes it.
TEST(CampaignProcess, RunsResumesAndReproduces) {
  const std::string file = writeCampaign("proc", std::string("name: proc\nruns: 6\nseed: 3\n") + kDispersions +
                                                     "pass:\n  outcome: STABILIZED\n  max_abs_ee_torque_nm: {max: 0.63}\n");
  const fs::path out = tmp() / "proc.campaign";
  fs::remove_all(out);
  const std::string cmd = kBin + "/grapple-campaign " + file + " --jobs 2 --out " + out.string();
  const auto first = runCommand(cmd + " --json");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const json j = json::parse(first.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << first.out;
  EXPECT_EQ(j["runs_done"], 6);
  EXPECT_EQ(j["passed"], 6);
  EXPECT_EQ(j["worst_runs"].size(), 5u);
  const std::string db = (out / "campaign.sqlite").string();
  const auto before = digests(db);
  ASSERT_EQ(before.size(), 6u);
  EXPECT_EQ(runCommand("sqlite3 " + db + " \"select count(*) from run_values\"").out, "18\n");
  EXPECT_NE(runCommand("sqlite3 " + db + " \"select count(*) from run_summary where key = 'measured_fmax_n'\"").out, "0\n");
  for (const auto& [run, d] : before) EXPECT_EQ(d.size(), 16u) << run;
  // The report folder: the page, a histogram per figure, a scatter per figure and dispersed key,
  // every image the page shows drawn, and the data behind each (one row per run).
  const std::string page = readFile(out / "report" / "index.html");
  EXPECT_NE(page.find("6 of 6 runs passed"), std::string::npos);
  EXPECT_NE(page.find("--only-run"), std::string::npos) << "the worst runs' rerun commands";
  int images = 0;
  for (std::size_t at = page.find("<img src='"); at != std::string::npos; at = page.find("<img src='", at + 1)) {
    const std::string src = page.substr(at + 10, page.find('\'', at + 10) - at - 10);
    EXPECT_TRUE(fs::exists(out / "report" / src)) << src;
    ++images;
  }
  EXPECT_EQ(images, 7 + 3 * 3) << "7 histograms, 3 figures against each of the 3 numeric dispersed keys";
  std::ifstream hist(out / "report" / "data" / "hist_measured_fmax_n.tsv");
  int rows = 0;
  for (std::string l; std::getline(hist, l);) rows += l.empty() || l[0] == '#' ? 0 : 1;
  EXPECT_EQ(rows, 6);

  const auto again = runCommand(cmd);
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find("holds 6 finished runs of this campaign: give --resume"), std::string::npos) << again.err;

  runCommand("sqlite3 " + db + " \"delete from runs where run in (1, 4)\"");
  const auto resumed = runCommand(cmd + " --resume --json");
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("2 runs to do (4 finished before)"), std::string::npos) << resumed.err;
  EXPECT_EQ(digests(db), before) << "the redone runs have the digests they had";

  const std::string stored4 =
      runCommand("sqlite3 " + db + " \"select summary from runs where run = 4\"").out;
  const auto alone = runCommand(cmd + " --only-run 4 --json");
  EXPECT_EQ(alone.exit_code, 0) << alone.err;
  EXPECT_EQ(json::parse(alone.out, nullptr, false).value("state_digest", ""), before.at(4));
  EXPECT_EQ(timeless(json::parse(alone.out, nullptr, false)), timeless(json::parse(stored4, nullptr, false)))
      << "a run alone gives the summary it gave in the campaign";

  // Ctrl-C in the middle: the finished runs are kept, the running ones not recorded.
  runCommand("sqlite3 " + db + " \"delete from runs\"");
  grapple::test_support::ChildProcess c(std::vector<std::string>{kBin + "/grapple-campaign", file, "--jobs", "1", "--out",
                                                                 out.string(), "--resume"},
                                        {.stdout_path = (tmp() / "int.out").string(),
                                         .stderr_path = (tmp() / "int.err").string(), .env = {}, .unset_env = {}});
  const auto t0 = std::chrono::steady_clock::now();
  while (digests(db).size() < 2 && std::chrono::steady_clock::now() - t0 < 30s) std::this_thread::sleep_for(50ms);
  c.signal(SIGINT);
  EXPECT_EQ(c.waitOrKill(20s), 130) << c.err();
  EXPECT_NE(c.err().find("--resume does the others"), std::string::npos) << c.err();
  const auto kept = digests(db);
  EXPECT_GE(kept.size(), 2u);
  EXPECT_LT(kept.size(), 6u);
  for (const auto& [run, d] : kept) EXPECT_EQ(d, before.at(run)) << run;
  EXPECT_EQ(runCommand(cmd + " --resume").exit_code, 0);
  EXPECT_EQ(digests(db), before);
}

// A campaign killed with SIGKILL (no teardown: its runs die with it, PR_SET_PDEATHSIG) and
// resumed gives the result file an uninterrupted campaign gives, but for the wall times.
TEST(CampaignProcess, KilledAndResumedGivesTheUninterruptedResult) {
  const std::string file = writeCampaign("kill", std::string("name: kill\nruns: 8\nseed: 9\n") + kDispersions +
                                                     "pass:\n  outcome: STABILIZED\n  max_ee_att_err: {max: 7.5e-4}\n");
  const fs::path whole = tmp() / "kill-whole", cut = tmp() / "kill-cut";
  fs::remove_all(whole);
  fs::remove_all(cut);
  const auto w = runCommand(kBin + "/grapple-campaign " + file + " --jobs 2 --out " + whole.string());
  ASSERT_NE(w.out.find("8 runs of 8 done"), std::string::npos) << w.out << w.err;
  grapple::test_support::ChildProcess c(std::vector<std::string>{kBin + "/grapple-campaign", file, "--jobs", "2", "--out",
                                                                 cut.string()},
                                        {.stdout_path = (tmp() / "kill.out").string(),
                                         .stderr_path = (tmp() / "kill.err").string(), .env = {}, .unset_env = {}});
  const auto t0 = std::chrono::steady_clock::now();
  while (digests((cut / "campaign.sqlite").string()).size() < 3 && std::chrono::steady_clock::now() - t0 < 30s)
    std::this_thread::sleep_for(20ms);
  c.signal(SIGKILL);
  EXPECT_EQ(c.waitOrKill(10s), 128 + SIGKILL);
  const std::size_t kept = digests((cut / "campaign.sqlite").string()).size();
  EXPECT_GE(kept, 3u);
  EXPECT_LT(kept, 8u) << "killed before the end";
  const auto r = runCommand(kBin + "/grapple-campaign " + file + " --jobs 2 --resume --out " + cut.string());
  EXPECT_NE(r.err.find(std::to_string(8 - kept) + " runs to do (" + std::to_string(kept) + " finished before)"), std::string::npos)
      << r.err;
  const std::string expected = deterministicContent(whole);
  EXPECT_EQ(std::count(expected.begin(), expected.end(), '\n'), 8) << expected;
  EXPECT_EQ(deterministicContent(cut), expected);
  EXPECT_EQ(r.exit_code, w.exit_code);
}

// The runs of one store come from one base scenario: changed after runs were recorded, the
// store refuses to resume, naming it.
TEST(CampaignProcess, AChangedBaseScenarioIsRefusedOnResume) {
  const fs::path scenario = tmp() / "changing.yaml";
  {
    std::string text = readFile(kScenarios + "/wang7dof-20.yaml");
    const std::string urdf = "urdf: robots/";
    text.replace(text.find(urdf), urdf.size(), "urdf: " + kScenarios + "/robots/");
    std::ofstream(scenario) << text;
  }
  const std::string file = (tmp() / "changing-campaign.yaml").string();
  std::ofstream(file) << "scenario: " << scenario.string() << "\nruns: 3\nseed: 1\n";
  const fs::path out = tmp() / "changing.campaign";
  fs::remove_all(out);
  const std::string cmd = kBin + "/grapple-campaign " + file + " --out " + out.string() + " --only-run 0";
  ASSERT_EQ(runCommand(cmd).exit_code, 0);
  std::ofstream(scenario, std::ios::app) << "# changed\n";
  const auto r = runCommand(kBin + "/grapple-campaign " + file + " --out " + out.string() + " --resume");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("holds runs of scenario " + scenario.string() + " as it was then; that file has changed since"),
            std::string::npos) << r.err;
}

// --mode processes: each run a whole five-process mission (its own run id, a domain per job
// slot) with the digest the one-process run gave for the same dispersed scenario.
TEST(CampaignProcess, ProcessesModeGivesTheInProcessDigests) {
  const std::string file = writeCampaign("modes", std::string("name: modes\nruns: 2\nseed: 11\n") + kDispersions);
  std::map<std::string, std::map<long long, std::string>> by_mode;
  for (const std::string mode : {"in-process", "processes"}) {
    const fs::path out = tmp() / ("modes-" + mode);
    fs::remove_all(out);
    const auto r = runCommand(kBin + "/grapple-campaign " + file + " --jobs 2 --domain-base 190 --mode " + mode +
                              " --out " + out.string());
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    by_mode[mode] = digests((out / "campaign.sqlite").string());
  }
  EXPECT_EQ(by_mode["in-process"].size(), 2u);
  EXPECT_EQ(by_mode["processes"], by_mode["in-process"]);
  EXPECT_TRUE(fs::exists(tmp() / "modes-processes" / "run-000001" / "log.sqlite")) << "each mission's own log";
}

// Beyond one machine: the exported Slurm array script (plain bash, run here task by task with
// SLURM_ARRAY_TASK_ID as Slurm would) and the GNU parallel job list (each line run by bash), then
// merge: the same runs with the same digests as the campaign run here at once; a store of
// another campaign is refused by merge.
TEST(CampaignExport, SlurmArrayAndParallelJobsMergeToTheSameRuns) {
  const std::string file = writeCampaign("exp", std::string("name: exp\nruns: 5\nseed: 5\n") + kDispersions +
                                                    "pass:\n  outcome: STABILIZED\n");
  const fs::path here = tmp() / "exp-here";
  fs::remove_all(here);
  ASSERT_EQ(runCommand(kBin + "/grapple-campaign " + file + " --jobs 2 --out " + here.string()).exit_code, 0);
  const auto expected = digests((here / "campaign.sqlite").string());
  ASSERT_EQ(expected.size(), 5u);

  const fs::path slurm = tmp() / "exp-slurm";
  fs::remove_all(slurm);
  const auto ex = runCommand(kBin + "/grapple-campaign export " + file + " --slurm " + slurm.string() + " --chunk 2");
  ASSERT_EQ(ex.exit_code, 0) << ex.err;
  const std::string script = readFile(slurm / "campaign.sbatch");
  EXPECT_NE(script.find("#SBATCH --array=0-2\n"), std::string::npos) << script;
  EXPECT_EQ(runCommand("bash -n " + (slurm / "campaign.sbatch").string()).exit_code, 0) << "the script parses";
  if (runCommand("command -v sbatch").exit_code == 0) {  // Slurm is not on this machine; where it is:
    EXPECT_EQ(runCommand("sbatch --test-only " + (slurm / "campaign.sbatch").string()).exit_code, 0);
  }
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(runCommand("SLURM_ARRAY_TASK_ID=" + std::to_string(k) + " bash " + (slurm / "campaign.sbatch").string()).exit_code, 0);
  const auto merged = runCommand(kBin + "/grapple-campaign merge " + slurm.string() + " --json");
  EXPECT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_NE(merged.err.find("merged 5 runs from 3 task folders"), std::string::npos) << merged.err;
  EXPECT_EQ(json::parse(merged.out, nullptr, false).value("passed", -1), 5) << merged.out;
  EXPECT_EQ(digests((slurm / "campaign.sqlite").string()), expected);

  const fs::path par = tmp() / "exp-parallel";
  fs::remove_all(par);
  ASSERT_EQ(runCommand(kBin + "/grapple-campaign export " + file + " --parallel " + par.string() + " --chunk 3").exit_code, 0);
  // Debian's GNU parallel (scripts/setup.sh installs it), two jobs at once.
  ASSERT_EQ(runCommand("command -v parallel").exit_code, 0) << "GNU parallel is not installed (Debian: parallel)";
  const auto ran = runCommand("parallel --will-cite --jobs 2 < " + (par / "jobs.txt").string());
  EXPECT_EQ(ran.exit_code, 0) << ran.err;
  EXPECT_EQ(runCommand(kBin + "/grapple-campaign merge " + par.string()).exit_code, 0);
  EXPECT_EQ(digests((par / "campaign.sqlite").string()), expected);

  // A task folder of another campaign in the export folder: refused, naming it.
  const std::string other = writeCampaign("other-exp", "runs: 1\nseed: 1\n");
  ASSERT_EQ(runCommand(kBin + "/grapple-campaign " + other + " --out " + (par / "task-9").string()).exit_code, 0);
  const auto mixed = runCommand(kBin + "/grapple-campaign merge " + par.string());
  EXPECT_EQ(mixed.exit_code, 1);
  EXPECT_NE(mixed.err.find("task-9/campaign.sqlite holds campaign file"), std::string::npos) << mixed.err;
  EXPECT_NE(runCommand(kBin + "/grapple-campaign export " + file).err.find("--slurm DIR or --parallel DIR"), std::string::npos);
}

// Runs that break a bound fail, the campaign exits 1, and the worst runs name what they broke;
// a dispersed value the scenario loader refuses is named before anything runs.
TEST(CampaignProcess, FailedRunsAreCountedAndNamed) {
  const std::string file = writeCampaign("fail", "name: fail\nruns: 3\nseed: 2\ndispersions:\n"
                                                 "  estimate.offset: {uniform: [0.1, 0.3]}\npass:\n  measured_fmax_n: {max: 1}\n");
  const fs::path out = tmp() / "fail.campaign";
  fs::remove_all(out);
  const auto r = runCommand(kBin + "/grapple-campaign " + file + " --out " + out.string() + " --json");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const json j = json::parse(r.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << r.out;
  EXPECT_EQ(j["passed"], 0);
  EXPECT_EQ(j["success_rate"], 0.0);
  EXPECT_EQ(j["worst_runs"].size(), 3u);
  EXPECT_NE(j["worst_runs"][0]["broken"][0].get<std::string>().find("measured_fmax_n"), std::string::npos) << j.dump();
  EXPECT_NE(r.err.find(", FAIL ("), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("): measured_fmax_n "), std::string::npos) << r.err;

  const std::string bad = writeCampaign("badvalue", "runs: 3\nseed: 2\ndispersions:\n  contact.restitution: {uniform: [1.5, 2]}\n");
  const auto b = runCommand(kBin + "/grapple-campaign " + bad + " --out " + (tmp() / "badvalue").string());
  EXPECT_EQ(b.exit_code, 1);
  EXPECT_NE(b.err.find("the dispersed scenario of run 0 does not load"), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("restitution"), std::string::npos) << b.err;
  EXPECT_FALSE(fs::exists(tmp() / "badvalue" / "run-000000")) << "nothing ran";
}
