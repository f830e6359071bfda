// grapple-analyze report on real mission logs (issue 15, docs/report.md): the table recomputed
// from the log alone equals the launcher's summary of the same run (two paths: the launcher took
// the events off the bus, the report reads them from the log), the HTML references only files it
// ships, and a log that is cut off, not grapple's, not SQLite or absent gives its message. One
// wang7dof-20 mission (~3 s wall in lockstep) is shared by the cases of a suite.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <set>
#include <string>

#include "grapple/mission_log/log_file.hpp"
#include "grapple/mission_log/mission_observer.hpp"
#include "grapple/scenario/scenario.hpp"
#include "grapple/test_support/cli_output.hpp"
#include "grapple/test_support/run_command.hpp"
#include "grapple/test_support/test_ids.hpp"

namespace {

namespace fs = std::filesystem;
using grapple::test_support::runCommand;
using nlohmann::json;

const std::string kBin = GRAPPLE_BIN_DIR;

fs::path tmpDir() {
  static const fs::path d = grapple::test_support::processTempDir("grapple_report_test");
  return d;
}

json lastJson(const std::string& out) { return grapple::test_support::lastJsonObject(out); }

struct Mission {
  std::string log;
  json summary;
  int rc = -1;
  std::string err;
};

std::string scenarioPath(const std::string& name) { return std::string(GRAPPLE_SOURCE_DIR) + "/scenarios/" + name + ".yaml"; }

Mission launch(const std::string& scenario_file, const std::string& tag, const std::string& extra = "") {
  Mission m;
  m.log = (tmpDir() / (tag + ".sqlite")).string();
  const auto r = runCommand(kBin + "/grapple-launch " + scenario_file + " --json --log " + m.log + " --domain " +
                            std::to_string(grapple::test_support::testDomain("report" + tag, 10, 200)) + " --run-id " +
                            grapple::test_support::testRunId(tag, "report-") + " " + extra);
  m.rc = r.exit_code;
  m.err = r.err;
  m.summary = lastJson(r.out);
  return m;
}

struct Report {
  int rc = -1;
  json j;
  std::string out, err;
};

Report report(const std::string& log, const std::string& dir, const std::string& extra = "") {
  Report rep;
  const auto r = runCommand(kBin + "/grapple-analyze report " + log + " --out " + dir + " --json " + extra);
  rep.rc = r.exit_code;
  rep.out = r.out;
  rep.err = r.err;
  if (r.exit_code == 0) rep.j = lastJson(r.out);
  return rep;
}

const json* findRow(const json& table, const std::string& quantity_prefix) {
  for (const auto& s : table["sections"])
    for (const auto& r : s["rows"])
      if (r.contains("quantity") && r["quantity"].get<std::string>().rfind(quantity_prefix, 0) == 0) return &r;
  return nullptr;
}

class ReportOfAMission : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { mission_ = new Mission(launch(scenarioPath("wang7dof-20"), "full")); }
  static void TearDownTestSuite() {
    delete mission_;
    mission_ = nullptr;
  }
  static Mission* mission_;
};
Mission* ReportOfAMission::mission_ = nullptr;

TEST_F(ReportOfAMission, TableEqualsTheLaunchersSummaryOfTheSameRun) {
  ASSERT_EQ(mission_->rc, 0) << mission_->err;
  ASSERT_EQ(mission_->summary.value("outcome", ""), "STABILIZED");
  const Report r = report(mission_->log, (tmpDir() / "full-report").string());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.j["outcome"], "STABILIZED");
  // Every measured key, recomputed from the log, equals the launcher's printed summary.
  const json& recomputed = r.j["summary"];
  ASSERT_GE(recomputed.size(), 20u);
  for (auto it = recomputed.begin(); it != recomputed.end(); ++it) {
    ASSERT_TRUE(mission_->summary.contains(it.key())) << it.key();
    EXPECT_EQ(it.value(), mission_->summary[it.key()]) << it.key();
  }
  EXPECT_TRUE(r.j["summary_mismatches"].is_array() && r.j["summary_mismatches"].empty()) << r.j["summary_mismatches"];
  // The table's rows show the same figures.
  const json* peak = findRow(r.j, "peak contact force");
  ASSERT_NE(peak, nullptr);
  EXPECT_EQ((*peak)["predicted"], mission_->summary["predicted_fmax_n"]);
  EXPECT_EQ((*peak)["measured"], mission_->summary["measured_fmax_n"]);
  const json* tz = findRow(r.j, "max |true target torque| z");
  ASSERT_NE(tz, nullptr);
  EXPECT_EQ((*tz)["measured"], mission_->summary["max_abs_ee_torque_nm"][2]);
  EXPECT_EQ((*tz)["limit"], 0.6);  // wang7dof-20's limit (detumble.md §5)
  EXPECT_EQ((*tz)["within"], true);
  const json* settled = findRow(r.j, "max base rate from");
  ASSERT_NE(settled, nullptr);
  EXPECT_EQ((*settled)["measured"], mission_->summary["max_base_rate_settled_rad_s"]);
  // The approach is flown smoothly: 370 N m swings before the plan-rate fix (docs/capture.md).
  EXPECT_LT(mission_->summary["max_approach_joint_torque_nm"].get<double>(), 100.0);
  EXPECT_EQ(r.j["run"]["state_digest"], mission_->summary["state_digest"]);
  // The plant's digest over what it published, recomputed from what the logger stored.
  EXPECT_EQ(r.j["run"]["state_digest_of_log"], mission_->summary["state_digest"]);
  EXPECT_EQ(r.j["run"]["dds"], mission_->summary["dds"]);
}

// The launcher's fallback when its bus observer missed a plan or event (MissionObserver::
// completeFromLog): an observer that saw nothing gets every event key from the log, with the
// launcher's values of the same run; one that saw everything gets nothing.
TEST_F(ReportOfAMission, AnObserverThatMissedTheBusIsCompletedFromTheLog) {
  ASSERT_EQ(mission_->summary.value("outcome", ""), "STABILIZED") << mission_->err;
  const grapple::scenario::Scenario sc = grapple::scenario::loadScenario(scenarioPath("wang7dof-20"));
  const grapple::mission_log::LogFile log(mission_->log);
  grapple::mission_log::MissionObserver blind(sc);
  const std::vector<std::string> filled = blind.completeFromLog(log);
  for (const char* key : {"capture_time_s", "predicted_iem_kg", "predicted_fmax_n", "measured_fmax_n",
                          "contact_time_s", "predicted_contact_time_s", "detumble_T_s"}) {
    EXPECT_NE(std::find(filled.begin(), filled.end(), key), filled.end()) << key;
  }
  const auto& ob = blind.observations();
  EXPECT_EQ(*ob.predicted_fmax_n, mission_->summary["predicted_fmax_n"].get<double>());
  EXPECT_EQ(*ob.predicted_iem_kg, mission_->summary["predicted_iem_kg"].get<double>());
  EXPECT_EQ(*ob.capture_time_s, mission_->summary["capture_time_s"].get<double>());
  EXPECT_EQ(*ob.detumble_T_s, mission_->summary["detumble_T_s"].get<double>());
  // The tracking error is judged against the capture's grasp and the plan's path, so those two
  // come from the log whole: the blind observer measures the same tracking as the launcher did.
  ASSERT_TRUE(blind.measureStatesFromLog(log));
  EXPECT_GT(blind.observations().max_ee_pos_err_m, 0.0);
  EXPECT_EQ(blind.observations().max_ee_pos_err_m, mission_->summary["max_ee_pos_err_m"].get<double>());
  EXPECT_EQ(blind.observations().max_ee_att_err, mission_->summary["max_ee_att_err"].get<double>());
  grapple::mission_log::MissionObserver seen(sc);
  seen.applyEventsFromLog(log);
  EXPECT_TRUE(seen.completeFromLog(log).empty());
}

TEST_F(ReportOfAMission, HtmlHoldsTheTableAndReferencesOnlyFilesItShips) {
  ASSERT_EQ(mission_->rc, 0) << mission_->err;
  const fs::path dir = tmpDir() / "html-report";
  const Report r = report(mission_->log, dir.string());
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::set<std::string> expected = {"contact_force", "approach",  "target_rate", "base_rate",
                                          "target_torque", "joints", "tracking"};
  std::set<std::string> figures;
  for (const auto& f : r.j["figures"]) figures.insert(f.get<std::string>());
  EXPECT_EQ(figures, expected);
  for (const std::string& f : figures) {
    for (const char* ext : {".svg", ".png", ".gp"}) {
      const fs::path p = dir / (f + ext);
      ASSERT_TRUE(fs::exists(p)) << p;
      EXPECT_GT(fs::file_size(p), 1000u) << p;
    }
  }
  // The contact figure draws the plant's sub-steps (grapple/contact_trace): their peak is the
  // measured one of the summary.
  {
    std::ifstream tsv(dir / "data" / "contact_trace.tsv");
    ASSERT_TRUE(tsv.good());
    std::string line;
    double peak = 0.0;
    int n = 0;
    while (std::getline(tsv, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream ss(line);
      double t_ms = 0.0, f = 0.0;
      ss >> t_ms >> f;
      peak = std::max(peak, f);
      ++n;
    }
    EXPECT_GT(n, 100);  // 10 us sub-steps over a ~1.6 ms compression
    EXPECT_NEAR(peak, mission_->summary["measured_fmax_n"].get<double>(), 1e-6 * peak);  // %.10g in the file
  }
  std::ifstream in(r.j["page"].get<std::string>());
  const std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(page.find("STABILIZED"), std::string::npos);
  EXPECT_NE(page.find("peak contact force"), std::string::npos);
  const std::regex ref(R"re((src|href)="([^"]*)")re");
  int refs = 0;
  for (std::sregex_iterator it(page.begin(), page.end(), ref), end; it != end; ++it) {
    const std::string target = (*it)[2];
    EXPECT_EQ(target.find("://"), std::string::npos) << target;  // opens with no network
    EXPECT_NE(target.rfind("/", 0), 0u) << target;               // relative to the page
    EXPECT_TRUE(fs::exists(dir / target)) << target;
    ++refs;
  }
  EXPECT_GE(refs, 3 * 7);
  // Markdown too.
  const Report md = report(mission_->log, dir.string(), "--format md");
  ASSERT_EQ(md.rc, 0) << md.err;
  EXPECT_TRUE(fs::exists(dir / "report.md"));
}

TEST_F(ReportOfAMission, ATruncatedLogAndOtherFilesGiveTheirMessages) {
  ASSERT_EQ(mission_->rc, 0) << mission_->err;
  const fs::path cut = tmpDir() / "cut.sqlite";
  {
    std::ifstream in(mission_->log, std::ios::binary);
    const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(cut, std::ios::binary) << all.substr(0, all.size() * 4 / 10);
  }
  Report r = report(cut.string(), (tmpDir() / "cut-report").string());
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.err.find("truncated or damaged"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(cut.string()), std::string::npos) << r.err;

  const fs::path other = tmpDir() / "other.sqlite";
  ASSERT_EQ(runCommand("sqlite3 " + other.string() + " 'create table x(a); insert into x values (1);'").exit_code, 0);
  r = report(other.string(), (tmpDir() / "other-report").string());
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.err.find("not a grapple log"), std::string::npos) << r.err;

  const fs::path text = tmpDir() / "notes.txt";
  std::ofstream(text) << "not a database\n";
  r = report(text.string(), (tmpDir() / "text-report").string());
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.err.find("not an SQLite file"), std::string::npos) << r.err;

  r = report((tmpDir() / "absent.sqlite").string(), (tmpDir() / "absent-report").string());
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmpDir() / "absent-report"));  // nothing written for a bad log
}

// A run that ends mid-approach (wang7dof-20 with sim.end_time_s 10 s, before its 23.6 s capture:
// TIMEOUT) still gets a report up to its end.
TEST(ReportOfAnAbortedRun, CoversTheRunUpToItsEnd) {
  std::ifstream in(scenarioPath("wang7dof-20"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string urdf = "urdf: robots/", end = "end_time_s: 90";
  ASSERT_NE(text.find(urdf), std::string::npos);
  ASSERT_NE(text.find(end), std::string::npos);
  text.replace(text.find(urdf), urdf.size(), "urdf: " + std::string(GRAPPLE_SOURCE_DIR) + "/scenarios/robots/");
  text.replace(text.find(end), end.size(), "end_time_s: 10");
  const fs::path short_yaml = tmpDir() / "wang7dof-20-short.yaml";
  std::ofstream(short_yaml) << text;
  const Mission m = launch(short_yaml.string(), "short");
  ASSERT_EQ(m.summary.value("outcome", ""), "TIMEOUT") << m.err;
  const Report r = report(m.log, (tmpDir() / "short-report").string());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.j["outcome"], m.summary["outcome"]);
  std::set<std::string> figures;
  for (const auto& f : r.j["figures"]) figures.insert(f.get<std::string>());
  EXPECT_TRUE(figures.count("approach") && figures.count("joints") && figures.count("target_rate")) << r.j["figures"];
  EXPECT_FALSE(figures.count("target_torque") || figures.count("tracking")) << r.j["figures"];  // never captured
  EXPECT_TRUE(r.j["summary"]["capture_time_s"].is_null());
}

}  // namespace
