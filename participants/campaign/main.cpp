// grapple-campaign CAMPAIGN.yaml [--jobs N] [--out DIR] [--mode in-process|processes] [--resume]
//   [--only-run I] [--json] [--domain-base D]
// A Monte Carlo campaign (issue 17, docs/campaigns.md): each run's dispersed scenario written
// out, run as its own process (grapple-analyze mission, or a whole grapple-launch mission with
// its own run id and domain), on a local pool of --jobs; each finished run recorded at once in
// DIR/campaign.sqlite; then the success rate with its 95 % Wilson interval, the percentiles of
// the mission's figures and the worst runs, each with the command that reruns it alone. Bad
// flags: exit 2; a bad campaign file: one line naming file, line and key, exit 1; interrupted:
// the finished runs kept, exit 130 (--resume does the rest); otherwise 0 when every run passed,
// 1 when some did not.
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <list>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "campaign.hpp"
#include "report.hpp"
#include "grapple/scenario/scenario.hpp"
#include "process.hpp"
#include "store.hpp"
#include "grapple/participant/number_flags.hpp"

namespace {

namespace fs = std::filesystem;
namespace gc = grapple::campaign;
using Clock = std::chrono::steady_clock;

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

struct Options {
  std::string campaign, out, mode = "in-process";
  int jobs = 2;
  bool resume = false, json = false;
  long long only_run = -1;
  int domain_base = 150;
};

fs::path binDir() { return fs::read_symlink("/proc/self/exe").parent_path(); }

std::string runDirName(std::uint64_t i) { return fmt::format("run-{:06d}", i); }

std::string quoteArg(const std::string& a) {
  if (a.find_first_of(" '\"\\$") == std::string::npos) return a;
  std::string q = "'";
  for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// One run as a child process (launch::Process: its own process group, it dies with the
// campaign), its folder and values.
struct Job {
  std::uint64_t run = 0;
  int slot = 0;
  Clock::time_point start;
  fs::path dir;
  std::vector<gc::Value> values;
  std::unique_ptr<grapple::launch::Process> proc;
  std::FILE* err = nullptr;  // the run's stderr.txt, its lines as they come
};

class Runner {
 public:
  Runner(const Options& o, const gc::Campaign& c, gc::Store& store) : o_(o), c_(c), store_(store), bin_(binDir()) {}

  // Runs `todo` on the pool; returns false when interrupted.
  bool run(const std::vector<std::uint64_t>& todo);

 private:
  void start(std::uint64_t run, int slot);
  void finish(Job& j);
  std::vector<std::string> argvFor(std::uint64_t run, int slot, const fs::path& scenario, const fs::path& dir) const;
  void progress(bool final);

  const Options& o_;
  const gc::Campaign& c_;
  gc::Store& store_;
  const fs::path bin_;
  std::list<Job> jobs_;
  std::vector<bool> busy_;
  std::size_t total_ = 0, done_ = 0, passed_ = 0;
  Clock::time_point t0_ = Clock::now();
};

std::vector<std::string> Runner::argvFor(std::uint64_t run, int slot, const fs::path& scenario, const fs::path& dir) const {
  if (o_.mode == "processes")
    return {(bin_ / "grapple-launch").string(), scenario.string(), "--json", "--domain",
            std::to_string(o_.domain_base + slot), "--run-id",
            fmt::format("campaign-{}-{}-{}", c_.name, run, getpid()), "--log", (dir / "log.sqlite").string()};
  return {(bin_ / "grapple-analyze").string(), "mission", scenario.string(), "--json"};
}

void Runner::start(std::uint64_t run, int slot) {
  Job j;
  j.run = run;
  j.slot = slot;
  j.dir = fs::path(o_.out) / runDirName(run);
  fs::create_directories(j.dir);
  j.values = gc::sampleRun(c_, run);
  const fs::path scenario = j.dir / "scenario.yaml";
  {
    std::ofstream f(scenario);
    f << gc::dispersedScenario(c_, j.values);
    if (!f) throw gc::CampaignError(fmt::format("{}: cannot write the dispersed scenario", scenario.string()));
  }
  std::remove((j.dir / "log.sqlite").c_str());  // a log of an interrupted earlier try
  j.start = Clock::now();
  j.proc = std::make_unique<grapple::launch::Process>(fmt::format("run {}", run), argvFor(run, slot, scenario, j.dir));
  j.err = std::fopen((j.dir / "stderr.txt").c_str(), "w");
  if (j.err == nullptr) throw gc::CampaignError(fmt::format("{}: cannot write", (j.dir / "stderr.txt").string()));
  busy_[static_cast<std::size_t>(slot)] = true;
  jobs_.push_back(std::move(j));
}

void Runner::finish(Job& j) {
  const grapple::launch::Process& p = *j.proc;
  std::ofstream(j.dir / "summary.out") << p.out();
  gc::RunRecord r;
  r.run = j.run;
  r.values = j.values;
  r.wall_time_s = std::chrono::duration<double>(Clock::now() - j.start).count();
  r.exit_code = p.exitCode();
  r.scenario = (j.dir / "scenario.yaml").string();
  r.command = fmt::format("grapple-campaign {} --out {} --only-run {}{}", quoteArg(fs::absolute(c_.file).string()),
                          quoteArg(fs::absolute(o_.out).string()), j.run, o_.mode == "processes" ? " --mode processes" : "");
  const std::size_t b = p.out().rfind("\n{");
  r.summary = nlohmann::json::parse(b == std::string::npos ? p.out() : p.out().substr(b + 1), nullptr, false);
  if (r.summary.is_discarded()) r.summary = nullptr;
  if (r.summary.is_object()) {
    r.outcome = r.summary.value("outcome", "");
    r.broken = gc::brokenBounds(c_, r.summary);
    r.passed = r.broken.empty();
  } else {  // no summary: why, from the run's own last words
    r.outcome = "ERROR";
    r.broken = {fmt::format("no summary ({}): {}", p.exitDescription(),
                            p.lastErrorLine().empty() ? p.lastLine() : p.lastErrorLine())};
  }
  store_.record(r);
  ++done_;
  if (r.passed) ++passed_;
  if (!isatty(2)) {
    std::string broken;
    for (const std::string& x : r.broken) broken += (broken.empty() ? "" : "; ") + x;
    std::fprintf(stderr, "grapple-campaign: run %llu: %s, %s (%.2f s)%s%s\n", static_cast<unsigned long long>(r.run),
                 r.outcome.c_str(), r.passed ? "pass" : "FAIL", r.wall_time_s, broken.empty() ? "" : ": ", broken.c_str());
  }
  progress(false);
}

// A terminal's progress bar: runs done, passed so far, time left.
void Runner::progress(bool final) {
  if (!isatty(2)) return;
  const double el = std::chrono::duration<double>(Clock::now() - t0_).count();
  const double left = done_ > 0 ? el / static_cast<double>(done_) * static_cast<double>(total_ - done_) : 0.0;
  const int width = 30, fill = total_ > 0 ? static_cast<int>(width * done_ / total_) : width;
  std::fprintf(stderr, "\r[%s%s] %zu/%zu runs, %zu passed, %.0f s left   %s", std::string(static_cast<std::size_t>(fill), '#').c_str(),
               std::string(static_cast<std::size_t>(width - fill), ' ').c_str(), done_, total_, passed_, left,
               final ? "\n" : "");
  std::fflush(stderr);
}

bool Runner::run(const std::vector<std::uint64_t>& todo) {
  total_ = todo.size();
  busy_.assign(static_cast<std::size_t>(o_.jobs), false);
  std::size_t next = 0;
  bool stopping = false;
  progress(false);
  while (next < todo.size() || !jobs_.empty()) {
    while (!g_stop && next < todo.size() && jobs_.size() < static_cast<std::size_t>(o_.jobs)) {
      int slot = 0;
      while (busy_[static_cast<std::size_t>(slot)]) ++slot;
      start(todo[next++], slot);
    }
    if (g_stop && !stopping) {  // the running ones are stopped, not recorded: --resume redoes them
      stopping = true;
      for (Job& j : jobs_) j.proc->signal(SIGTERM);
      next = todo.size();
    }
    for (auto it = jobs_.begin(); it != jobs_.end();) {
      it->proc->pump(it->err);
      if (it->proc->running()) {
        ++it;
        continue;
      }
      it->proc->pump(it->err);  // what it wrote last
      if (!stopping) finish(*it);
      std::fclose(it->err);
      busy_[static_cast<std::size_t>(it->slot)] = false;
      it = jobs_.erase(it);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  progress(true);
  return !g_stop;
}

// The report folder (HTML, figures); a failure to draw is said, the results stay.
void writeReportOrSay(const nlohmann::ordered_json& j, const std::vector<gc::RunRecord>& runs, const gc::Store& store,
                      const fs::path& dir) {
  try {
    const std::vector<std::string> figures = gc::writeReport(j, runs, dir);
    std::fprintf(stderr, "grapple-campaign: report: %s (%zu figures)\n", (dir / "index.html").string().c_str(), figures.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "grapple-campaign: warning: no report: %s (the results are in %s)\n", e.what(), store.path().c_str());
  }
}

// --only-run: that run's record (its summary with --json). Exit 0 when it passed.
int printRun(const gc::Store& store, std::uint64_t run, bool json) {
  for (const gc::RunRecord& r : store.all()) {
    if (r.run != run) continue;
    if (json) {
      std::printf("%s\n", r.summary.dump().c_str());
    } else {
      std::string values, broken;
      for (const gc::Value& v : r.values) values += (values.empty() ? "" : ", ") + v.key + " = " + v.text;
      for (const std::string& b : r.broken) broken += (broken.empty() ? "" : "; ") + b;
      std::printf("run %llu: %s, %s%s%s\nvalues: %s\nscenario: %s\nstate_digest: %s\n",
                  static_cast<unsigned long long>(r.run), r.outcome.c_str(), r.passed ? "pass" : "FAIL",
                  broken.empty() ? "" : ": ", broken.c_str(), values.c_str(), r.scenario.c_str(),
                  r.summary.is_object() ? r.summary.value("state_digest", "").c_str() : "");
    }
    std::fflush(stdout);
    return r.passed ? 0 : 1;
  }
  return 1;
}

}  // namespace

// grapple-campaign export CAMPAIGN.yaml (--slurm DIR | --parallel DIR) [--chunk N] [--mode M]:
// the campaign as a Slurm job array (one task per chunk of runs) or a GNU parallel job list (one
// job per chunk), each task calling grapple-campaign --only-run into its own results folder
// under DIR; then grapple-campaign merge DIR. The folders must be on a file system every host
// sees (the campaign file, the scenario, the binaries and DIR).
int exportCommand(int argc, char** argv) {
  CLI::App app{"grapple-campaign export: the campaign as a Slurm job array or a GNU parallel job list"};
  std::string campaign, slurm, parallel, mode = "in-process";
  std::uint64_t chunk = 10;
  app.add_option("campaign", campaign, "campaign YAML")->required();
  auto* s = app.add_option("--slurm", slurm, "write DIR/campaign.sbatch (sbatch it), results under DIR/task-K");
  auto* p = app.add_option("--parallel", parallel, "write DIR/jobs.txt (parallel < DIR/jobs.txt), results under DIR/task-K");
  s->excludes(p);
  app.add_option("--chunk", chunk, "runs per task (default 10)")->check(CLI::Range(1, 1000000));
  app.add_option("--mode", mode, "in-process (default) or processes")->check(CLI::IsMember({"in-process", "processes"}));
  try {
    app.parse(argc, argv);
    if (slurm.empty() && parallel.empty()) throw CLI::ValidationError("export", "give --slurm DIR or --parallel DIR");
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    const gc::Campaign c = gc::loadCampaign(campaign);
    const fs::path dir = fs::absolute(slurm.empty() ? parallel : slurm);
    fs::create_directories(dir);
    const std::string exe = (binDir() / "grapple-campaign").string();
    const std::string file = fs::absolute(campaign).string();
    const std::uint64_t tasks = (c.runs + chunk - 1) / chunk;
    // One task: runs [k * chunk, min((k + 1) * chunk, runs)) into DIR/task-k.
    const auto taskLine = [&](const std::string& k) {
      return fmt::format("first=$(({0} * {1})); last=$((first + {1} - 1)); [ $last -ge {2} ] && last={3}; "
                         "for i in $(seq $first $last); do {4} {5} --out {6}/task-{0} --only-run $i --mode {7} || true; done",
                         k, chunk, c.runs, c.runs - 1, quoteArg(exe), quoteArg(file), quoteArg(dir.string()), mode);
    };
    if (!slurm.empty()) {
      std::ofstream f(dir / "campaign.sbatch");
      f << "#!/bin/bash\n"
        << fmt::format("# grapple-campaign export of {} ({} runs, {} per task): sbatch {}, then\n", file, c.runs, chunk,
                       (dir / "campaign.sbatch").string())
        << fmt::format("#   {} merge {}\n", exe, dir.string())
        << fmt::format("#SBATCH --job-name=grapple-{}\n", c.name) << fmt::format("#SBATCH --array=0-{}\n", tasks - 1)
        << fmt::format("#SBATCH --output={}/slurm-%A_%a.out\n", dir.string())
        << (mode == "processes" ? "#SBATCH --cpus-per-task=2\n" : "#SBATCH --cpus-per-task=1\n") << "set -u\n"
        << taskLine("${SLURM_ARRAY_TASK_ID}") << "\n";
      std::printf("%s: %llu array tasks of %llu runs; sbatch it, then grapple-campaign merge %s\n",
                  (dir / "campaign.sbatch").string().c_str(), static_cast<unsigned long long>(tasks),
                  static_cast<unsigned long long>(chunk), dir.string().c_str());
    } else {
      std::ofstream f(dir / "jobs.txt");
      for (std::uint64_t k = 0; k < tasks; ++k) f << "bash -c " << quoteArg(taskLine(std::to_string(k))) << "\n";
      std::printf("%s: %llu jobs of %llu runs; parallel --jobs N < %s (or --sshloginfile HOSTS), then grapple-campaign "
                  "merge %s\n", (dir / "jobs.txt").string().c_str(), static_cast<unsigned long long>(tasks),
                  static_cast<unsigned long long>(chunk), (dir / "jobs.txt").string().c_str(), dir.string().c_str());
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "grapple-campaign: error: %s\n", e.what());
    return 1;
  }
}

// grapple-campaign merge DIR [--json]: every DIR/task-*/campaign.sqlite (or the stores given)
// into DIR/campaign.sqlite, then the campaign's report.
int mergeCommand(int argc, char** argv) {
  CLI::App app{"grapple-campaign merge: the results of an exported campaign's tasks into one store"};
  std::string dir;
  bool json = false;
  app.add_option("dir", dir, "the export folder (its task-*/campaign.sqlite)")->required()->check(CLI::ExistingDirectory);
  app.add_flag("--json", json, "print the report as one JSON object");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    std::vector<std::string> parts;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_directory() && e.path().filename().string().rfind("task-", 0) == 0 && fs::exists(e.path() / "campaign.sqlite"))
        parts.push_back((e.path() / "campaign.sqlite").string());
    std::sort(parts.begin(), parts.end());
    if (parts.empty()) throw gc::CampaignError(fmt::format("{}: no task-*/campaign.sqlite to merge", dir));
    const std::string into = (fs::path(dir) / "campaign.sqlite").string();
    const std::size_t n = gc::Store::merge(into, parts);
    std::fprintf(stderr, "grapple-campaign: merged %zu runs from %zu task folders into %s\n", n, parts.size(), into.c_str());
    const gc::Campaign c = gc::Store::recorded(into);
    gc::Store store(into, c, "merged");
    const std::vector<gc::RunRecord> runs = store.all();
    const nlohmann::ordered_json j = gc::summarize(c, store.path(), runs);
    if (json) std::printf("%s\n", j.dump().c_str());
    else gc::printSummary(j);
    std::fflush(stdout);
    writeReportOrSay(j, runs, store, fs::path(dir) / "report");
    return j["passed"] == j["runs_done"] && j["runs_done"] == j["runs"] ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "grapple-campaign: error: %s\n", e.what());
    return 1;
  }
}

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "export") return exportCommand(argc - 1, argv + 1);
  if (argc > 1 && std::string(argv[1]) == "merge") return mergeCommand(argc - 1, argv + 1);
  CLI::App app{"grapple-campaign: Monte Carlo campaigns of dispersed missions (docs/campaigns.md)\n"
               "  grapple-campaign export CAMPAIGN.yaml --slurm DIR | --parallel DIR [--chunk N]\n"
               "  grapple-campaign merge DIR"};
  Options o;
  app.add_option("campaign", o.campaign, "campaign YAML")->required();
  app.add_option("--jobs", o.jobs, "runs at once on this host (default 2)")->check(CLI::Range(1, 256));
  app.add_option("--out", o.out, "results folder (default: ./NAME.campaign)");
  app.add_option("--mode", o.mode, "in-process: grapple-analyze mission per run (default); processes: grapple-launch per run")
      ->check(CLI::IsMember({"in-process", "processes"}));
  app.add_flag("--resume", o.resume, "do the runs the results folder does not hold yet");
  app.add_option("--only-run", o.only_run, "run this one run alone (as recorded: the same values)")
      ->check(grapple::participant::kNonNegativeNumber);
  app.add_flag("--json", o.json, "print the campaign's figures as one JSON object");
  app.add_option("--domain-base", o.domain_base, "--mode processes: job slot k runs on DDS domain D + k (default 150)")
      ->check(CLI::Range(0, 200));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    const gc::Campaign c = gc::loadCampaign(o.campaign);
    if (o.only_run >= 0 && static_cast<std::uint64_t>(o.only_run) >= c.runs)
      throw gc::CampaignError(fmt::format("--only-run {}: the campaign has runs 0..{}", o.only_run, c.runs - 1));
    if (o.mode == "processes" && o.domain_base + o.jobs - 1 > 232)
      throw gc::CampaignError(fmt::format("--domain-base {} + --jobs {} passes DDS domain 232", o.domain_base, o.jobs));
    if (o.out.empty()) o.out = c.name + ".campaign";
    fs::create_directories(o.out);
    gc::Store store((fs::path(o.out) / "campaign.sqlite").string(), c, o.mode);
    const std::set<std::uint64_t> finished = store.finishedRuns();
    std::vector<std::uint64_t> todo;
    if (o.only_run >= 0) {
      todo.push_back(static_cast<std::uint64_t>(o.only_run));
    } else {
      if (!finished.empty() && !o.resume)
        throw gc::CampaignError(fmt::format("{} holds {} finished runs of this campaign: give --resume to do the other "
                                            "{}, or another --out", o.out, finished.size(), c.runs - finished.size()));
      for (std::uint64_t i = 0; i < c.runs; ++i)
        if (!finished.count(i)) todo.push_back(i);
    }
    // Run 0's dispersed scenario must load before anything runs (a key the loader refuses).
    {
      const fs::path probe = fs::path(o.out) / "check-scenario.yaml";
      std::ofstream(probe) << gc::dispersedScenario(c, gc::sampleRun(c, todo.empty() ? 0 : todo.front()));
      try {
        (void)grapple::scenario::loadScenario(probe.string());
      } catch (const std::exception& e) {
        throw gc::CampaignError(fmt::format("{}: the dispersed scenario of run {} does not load: {}", c.file,
                                            todo.empty() ? 0 : todo.front(), e.what()));
      }
      fs::remove(probe);
    }
    // The pool looks at the flag every 5 ms and then stops the running jobs.
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    for (const int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &sa, nullptr);
    std::fprintf(stderr, "grapple-campaign: %s: %zu runs to do (%zu finished before), %d at once, mode %s\n",
                 c.name.c_str(), todo.size(), finished.size(), o.jobs, o.mode.c_str());
    Runner runner(o, c, store);
    const bool complete = runner.run(todo);
    if (o.only_run >= 0 && complete) return printRun(store, static_cast<std::uint64_t>(o.only_run), o.json);
    const std::vector<gc::RunRecord> runs = store.all();
    const nlohmann::ordered_json j = gc::summarize(c, store.path(), runs);
    if (o.json) std::printf("%s\n", j.dump().c_str());
    else gc::printSummary(j);
    std::fflush(stdout);
    writeReportOrSay(j, runs, store, fs::path(o.out) / "report");
    if (!complete) {
      std::fprintf(stderr, "grapple-campaign: interrupted: %s of %llu runs recorded in %s; --resume does the others\n",
                   j["runs_done"].dump().c_str(), static_cast<unsigned long long>(c.runs), store.path().c_str());
      return 130;
    }
    return j["passed"] == j["runs_done"] ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "grapple-campaign: error: %s\n", e.what());
    return 1;
  }
}
