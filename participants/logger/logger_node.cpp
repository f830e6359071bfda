#include "logger_node.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <chrono>
#include <fstream>
#include <optional>
#include <sstream>
#include <cstdio>
#include <ctime>
#include <memory>
#include <thread>
#include <type_traits>

#include <fmt/format.h>

#include "grapple/participant/heartbeat.hpp"
#include "grapple/monitor/topic_table.hpp"
#include "grapple/scenario/scenario.hpp"
#include "seq_tracker.hpp"

#ifndef GRAPPLE_VERSION
#define GRAPPLE_VERSION "unknown"
#endif

namespace grapple::logger_node {
namespace {

using Json = monitor::Json;

double monotonicS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double unixS() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}
double cpuS() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::optional<std::string> fileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The scenario file and its robot's URDF as they are now (the run's sources, table `sources`).
// A scenario that cannot be read or loaded is recorded as far as it goes, with a warning: the
// logger logs whatever runs, the launcher has judged the scenario.
std::vector<RunInfo::Source> runSources(const std::string& scenario_path) {
  std::vector<RunInfo::Source> out;
  if (scenario_path.empty()) return out;
  const std::optional<std::string> yaml = fileText(scenario_path);
  if (!yaml) {
    std::fprintf(stderr, "grapple-logger: warning: cannot read scenario %s: the log records its path only\n",
                 scenario_path.c_str());
    return out;
  }
  out.push_back({"scenario", scenario_path, *yaml});
  try {
    const scenario::Scenario sc = scenario::loadScenarioFromString(*yaml, scenario_path);
    if (const std::optional<std::string> urdf = fileText(sc.robot.urdf_path))
      out.push_back({"robot", sc.robot.urdf_path, *urdf});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "grapple-logger: warning: scenario %s does not load (%s): its robot is not recorded\n",
                 scenario_path.c_str(), e.what());
  }
  return out;
}

// Samples taken per topic per pass, so one busy topic cannot starve the others' readers.
constexpr int kPerPass = 256;

// One logged topic: its name, its count and its seq accounting.
struct TopicPart {
  explicit TopicPart(std::string_view n) : topic(n) {}
  std::string topic;
  std::uint64_t logged = 0;
  SeqTracker seq;

  std::uint64_t unloggable = 0;  // samples without a finite header.sim_time_s (not logged)

  void recordGap(LogStore& store, const msg::Header& h, SeqResult gap, double wall, double now) {
    const std::uint64_t missing = gap.lost;
    store.recordGap(topic, h.writer_id, gap.previous, h.seq, wall, now);
    std::fprintf(stderr, "grapple-logger: warning: %s from '%s': %llu samples missing before seq %llu (step %llu)\n",
                 topic.c_str(), h.writer_id.c_str(), static_cast<unsigned long long>(missing),
                 static_cast<unsigned long long>(h.seq), static_cast<unsigned long long>(h.step));
  }
  void refuseUnloggable(const msg::Header& h) {
    if (unloggable++ == 0)
      std::fprintf(stderr, "grapple-logger: warning: %s: a sample from '%s' with header.sim_time_s %g not logged "
                   "(counted as unloggable)\n", topic.c_str(), h.writer_id.c_str(), h.sim_time_s);
  }

  // Appends one sample (its JSON in `payload`) unless it is a re-send; records gaps. A sample
  // whose header time is not finite (no participant of a mission writes one; a malformed
  // sample from a peer can hold anything) has no place in `samples` (sim_time_s NOT NULL, and
  // SQLite stores NaN as NULL): counted, reported once per topic, not logged.
  void log(LogStore& store, const msg::Header& h, std::uint64_t instance, double wall, double now,
           const std::string& payload) {
    if (!std::isfinite(h.sim_time_s)) {
      refuseUnloggable(h);
      return;
    }
    const SeqResult r = seq.observe(h.writer_id, h.seq, instance);
    if (r.verdict == SeqVerdict::kDuplicate) return;
    if (r.verdict == SeqVerdict::kFirst && h.seq > 0) {
      std::fprintf(stderr, "grapple-logger: warning: %s from '%s' starts at seq %llu (sent before this logger "
                   "matched the writer, or beyond its history depth)\n",
                   topic.c_str(), h.writer_id.c_str(), static_cast<unsigned long long>(h.seq));
    }
    if (r.verdict == SeqVerdict::kGap) recordGap(store, h, r, wall, now);
    store.append(topic, h, wall, payload, now);
    ++logged;
  }
};

// One reader and the topics it logs (one; three for grapple/step_state).
class TopicSink {
 public:
  virtual ~TopicSink() = default;
  // Takes up to `max` samples into the store. Returns how many were taken.
  virtual int drain(LogStore& store, int max) = 0;
  virtual bus::ReaderBase& reader() = 0;
  std::vector<TopicPart> parts;
  // Set by the mission_status sink on a terminal phase.
  bool terminal = false;
  msg::Phase terminal_phase = msg::Phase::kInit;
};

template <class T>
class TypedSink final : public TopicSink {
 public:
  TypedSink(bus::Participant& p, const bus::Topic<T>& topic) : reader_(p.createReader(topic)) {
    parts.emplace_back(topic.name);
  }

  int drain(LogStore& store, int max) override {
    int n = 0;
    while (n < max && reader_->take(sample_, std::chrono::nanoseconds(0))) {
      ++n;
      payload_ = monitor::toJson(sample_).dump();
      parts[0].log(store, sample_.header, reader_->lastWriter(), unixS(), monotonicS(), payload_);
      if constexpr (std::is_same_v<T, msg::MissionStatus>) {
        // The logger reads no scenario: CAPTURED never ends it (a capture-only mission's
        // launcher stops it after the controller's last step).
        if (!terminal && msg::isTerminal(sample_.phase, false)) {
          terminal = true;
          terminal_phase = sample_.phase;
        }
      }
    }
    return n;
  }
  bus::ReaderBase& reader() override { return *reader_; }

 private:
  std::unique_ptr<bus::Reader<T>> reader_;
  T sample_{};
  std::string payload_;
};

// grapple/step_state, logged as the clock, robot_state and target_state samples it holds (the
// plant writes the same samples, headers and all, on those topics): the log's tables are the
// contract topics', and a mission's states reach the logger in one datagram a step.
class StepStateSink final : public TopicSink {
 public:
  StepStateSink(bus::Participant& p, bool clock, bool robot, bool target) : reader_(p.createReader(bus::kStepState)) {
    if (clock) clock_ = add(bus::kClock.name);
    if (robot) robot_ = add(bus::kRobotState.name);
    if (target) target_ = add(bus::kTargetState.name);
  }

  int drain(LogStore& store, int max) override {
    int n = 0;
    while (n < max && reader_->take(sample_, std::chrono::nanoseconds(0))) {
      ++n;
      const double wall = unixS(), now = monotonicS();
      if (clock_ >= 0) logPart(store, clock_, sample_.step_clock, wall, now);
      if (robot_ >= 0) logPart(store, robot_, sample_.robot, wall, now);
      if (target_ >= 0) logPart(store, target_, sample_.target, wall, now);
    }
    return n;
  }
  bus::ReaderBase& reader() override { return *reader_; }

 private:
  int add(std::string_view topic) {
    parts.emplace_back(topic);
    return static_cast<int>(parts.size()) - 1;
  }
  template <class M>
  void logPart(LogStore& store, int part, const M& m, double wall, double now) {
    payload_ = monitor::toJson(m).dump();
    parts[static_cast<std::size_t>(part)].log(store, m.header, reader_->lastWriter(), wall, now, payload_);
  }
  std::unique_ptr<bus::Reader<msg::StepState>> reader_;
  msg::StepState sample_{};
  std::string payload_;
  int clock_ = -1, robot_ = -1, target_ = -1;
};

std::string hostName() {
  char buf[256] = {};
  if (gethostname(buf, sizeof(buf) - 1) != 0) return "unknown";
  return buf;
}

}  // namespace

std::string defaultLogPath(const std::string& run_id) {
  if (!run_id.empty()) return "grapple-" + run_id + ".sqlite";
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y%m%d-%H%M%S", &tm);
  return std::string("grapple-") + buf + ".sqlite";
}

Json summaryJson(const RunSummary& s) {
  Json topics = Json::object();
  for (const TopicStats& t : s.topics) {
    topics[t.topic] = Json{{"logged", t.logged},         {"lost", t.lost},
                           {"gaps", t.gaps},             {"missed_at_start", t.missed_at_start},
                           {"duplicates", t.duplicates},
                           {"restarts", t.restarts},     {"writers", t.writers}};
  }
  Json j{{"log", s.log},
         {"samples_logged", s.samples_logged},
         {"samples_lost", s.samples_lost},
         {"samples_missed_at_start", s.samples_missed_at_start},
         {"samples_unloggable", s.samples_unloggable},
         {"stop_reason", s.stop_reason}};
  if (!s.terminal_phase.empty()) j["terminal_phase"] = s.terminal_phase;
  j["wall_time_s"] = s.wall_time_s;
  j["cpu_time_s"] = s.cpu_time_s;
  j["commits"] = s.commits;
  j["topics"] = std::move(topics);
  return j;
}

namespace {

bool isStatePart(std::string_view n) {
  return n == bus::kClock.name || n == bus::kRobotState.name || n == bus::kTargetState.name;
}

// Which topics: all, or the --topics subset (validated before anything is opened). All: the
// plant's states come from grapple/step_state, logged as the clock, robot_state and
// target_state samples it carries (one reader instead of three; the plant writes those three
// topics only for readers of their own).
std::vector<const monitor::TopicEntry*> selectTopics(const std::vector<std::string>& topics) {
  std::vector<const monitor::TopicEntry*> entries;
  for (const monitor::TopicEntry& e : monitor::topicTable()) {
    if (topics.empty()) {
      // All: not the heartbeats (supervision, not the mission; --topics grapple/heartbeat logs them).
      if (!isStatePart(e.name) && e.name != bus::kHeartbeat.name) entries.push_back(&e);
      continue;
    }
    for (const std::string& name : topics) {
      if (&monitor::resolveTopic(name) == &e) {
        entries.push_back(&e);
        break;
      }
    }
  }
  const bool step_state = std::any_of(entries.begin(), entries.end(),
                                      [](const monitor::TopicEntry* e) { return e->name == bus::kStepState.name; });
  if (!step_state) return entries;
  for (const monitor::TopicEntry* e : entries) {
    if (isStatePart(e->name)) {
      throw std::invalid_argument(fmt::format(
          "--topics: {} and {} together would log the plant's {} twice (step_state holds clock, robot_state and "
          "target_state)", bus::kStepState.name, e->name, e->short_name));
    }
  }
  return entries;
}

// What the log's tables hold (the run table's `topics`).
std::string topicList(const std::vector<const monitor::TopicEntry*>& entries) {
  std::string list;
  for (const monitor::TopicEntry* e : entries) {
    const std::string name = e->name == bus::kStepState.name
                                 ? fmt::format("{},{},{}", bus::kClock.name, bus::kRobotState.name, bus::kTargetState.name)
                                 : std::string(e->name);
    list += (list.empty() ? "" : ",") + name;
  }
  return list;
}

RunInfo runInfo(const NodeOptions& o, const std::string& topics) {
  RunInfo info;
  info.run_id = o.run_id;
  info.vendor = std::string(bus::vendorName(o.vendor));
  info.domain = o.domain;
  info.scenario = o.scenario;
  info.topics = topics;
  info.grapple_version = GRAPPLE_VERSION;
  info.host = hostName();
  info.pid = getpid();
  info.start_wall_time = unixS();
  info.sources = runSources(o.scenario);
  return info;
}

using Sinks = std::vector<std::unique_ptr<TopicSink>>;

void addSink(bus::Participant& participant, const monitor::TopicEntry* e, Sinks& sinks) {
  if (e->name == bus::kStepState.name) {
    sinks.push_back(std::make_unique<StepStateSink>(participant, true, true, true));
    return;
  }
  monitor::visitTopic(*e, [&](const auto& topic) {
    using T = typename std::decay_t<decltype(topic)>::Message;
    sinks.push_back(std::make_unique<TypedSink<T>>(participant, topic));
  });
}

// The writers the run will have, matched as this logger sees them (NodeOptions::wait_writers),
// before the contact_trace reader exists: the plant waits for that reader before step 0
// (--trace-readers), so no step runs before this logger has the writers. Samples arriving
// meanwhile are logged.
void waitForWriters(const NodeOptions& o, const std::atomic<bool>& stop, Sinks& sinks, LogStore& store) {
  std::vector<std::pair<bus::ReaderBase*, int>> wanted;
  for (const auto& [name, count] : o.wait_writers) {
    const std::string full(monitor::resolveTopic(name).name);
    const bool is_step_state = full == bus::kStepState.name;  // its sink's parts are the three contract topics
    const auto it = std::find_if(sinks.begin(), sinks.end(), [&](const auto& sk) {
      if (is_step_state) return dynamic_cast<const StepStateSink*>(sk.get()) != nullptr;
      return std::any_of(sk->parts.begin(), sk->parts.end(), [&](const TopicPart& part) { return part.topic == full; });
    });
    if (it == sinks.end()) throw std::invalid_argument("--wait-writers: topic " + full + " is not logged (--topics)");
    wanted.emplace_back(&(*it)->reader(), count);
  }
  const double until = monotonicS() + o.wait_s;
  const auto matched = [&] {
    return std::all_of(wanted.begin(), wanted.end(), [](const auto& w) { return w.first->matchedWriters() >= w.second; });
  };
  while (!matched() && monotonicS() < until && !stop.load()) {
    for (const auto& sk : sinks) sk->drain(store, kPerPass);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  for (const auto& [r, count] : wanted)
    if (r->matchedWriters() < count)
      std::fprintf(stderr, "grapple-logger: warning: %d of %d writer(s) matched within --wait-s %g s (%s): logging "
                           "anyway; what they sent before is counted as missed at start\n",
                   r->matchedWriters(), count, o.wait_s, r->describe().c_str());
}

// Logs until a signal, the drain time after a terminal phase (--until-terminal) or --timeout
// without samples; then what the readers already hold (bounded: writers may still be sending).
void logUntilTheEnd(const NodeOptions& o, const std::atomic<bool>& stop, const Sinks& sinks, LogStore& store,
                    RunSummary& summary, participant::Heartbeat& heartbeat) {
  double last_sample = monotonicS();
  double terminal_at = -1.0;
  const auto pass = [&] {
    int n = 0;
    for (const auto& s : sinks) n += s->drain(store, kPerPass);
    return n;
  };
  while (true) {
    heartbeat.beat();
    if (stop.load()) {
      summary.stop_reason = "signal";
      break;
    }
    const int n = pass();
    const double now = monotonicS();
    store.flushIfDue(now);
    if (n > 0) last_sample = now;
    if (o.until_terminal && terminal_at < 0) {
      for (const auto& s : sinks) {
        if (s->terminal) {
          terminal_at = now;
          summary.terminal_phase = std::string(monitor::toName(s->terminal_phase));
        }
      }
    }
    if (terminal_at >= 0 && now - terminal_at >= o.drain_s) {
      summary.stop_reason = "terminal";
      break;
    }
    if (o.timeout_s > 0 && now - last_sample >= o.timeout_s) {
      summary.stop_reason = "timeout";
      break;
    }
    if (n == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  // Everything the readers hold, and what is still being delivered: a participant waits for its
  // writers' acknowledgments before it exits, and a sample is acknowledged once it is in these
  // readers (their histories hold up to 100,000 samples: a logger short of CPU can be that far
  // behind the plant). So it is taken until the readers stay empty for 50 ms. Bounded: once no
  // writer is matched any more (the end of a run: the tail must not be lost) at kFinalDrainS,
  // below the launcher's 10 s grace; while writers still send (a logger stopped in the middle of
  // a live run), at 0.5 s, as what they send after the stop is not this logger's to take.
  constexpr double kFinalDrainS = 8.0, kLiveDrainS = 0.5;
  const auto writers_left = [&] {
    return std::any_of(sinks.begin(), sinks.end(), [](const auto& sk) { return sk->reader().matchedWriters() > 0; });
  };
  const double drain_start = monotonicS();
  double quiet_since = drain_start;
  while (monotonicS() - quiet_since < 0.05) {
    const double since = monotonicS() - drain_start;
    if (since >= kLiveDrainS && writers_left()) break;
    if (since >= kFinalDrainS) {
      std::fprintf(stderr, "grapple-logger: warning: still taking samples %.0f s after the stop (its readers held more "
                           "than it could log in that time): the rest is not logged\n", kFinalDrainS);
      break;
    }
    if (pass() > 0) {
      quiet_since = monotonicS();
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
}

// Each topic's counts into the summary and the log's topic_stats.
void countTopics(const Sinks& sinks, RunSummary& summary) {
  for (const auto& s : sinks) {
    for (const TopicPart& part : s->parts) {
      TopicStats t;
      t.topic = part.topic;
      t.logged = part.logged;
      // seq counts from 0 per writer (the bus stamps it), so a first seq > 0 is missing samples
      // too: the launcher's samples_lost must say the log is incomplete however it happened.
      t.gaps = part.seq.lost();
      t.lost = t.gaps + part.seq.missedAtStart();
      t.missed_at_start = part.seq.missedAtStart();
      t.duplicates = part.seq.duplicates();
      t.restarts = part.seq.restarts();
      t.writers = part.seq.writers();
      summary.samples_logged += t.logged;
      summary.samples_lost += t.lost;
      summary.samples_missed_at_start += t.missed_at_start;
      summary.samples_unloggable += part.unloggable;
      summary.topics.push_back(t);
    }
  }
}

}  // namespace

RunSummary run(const NodeOptions& o, const std::atomic<bool>& stop) {
  const double start_mono = monotonicS();
  const double start_cpu = cpuS();
  const std::vector<const monitor::TopicEntry*> entries = selectTopics(o.topics);
  RunSummary summary;
  summary.log = o.log.empty() ? defaultLogPath(o.run_id) : o.log;
  const RunInfo info = runInfo(o, topicList(entries));
  LogStore store(summary.log, info, o.store);  // before DDS: a bad path fails fast

  // A continued log (--append): each topic's counts and each writer's last seq as the log holds
  // them, so the samples of the gap are counted lost (a seq gap) and the re-sent history of the
  // transient-local topics is not logged twice.
  const std::vector<LoggedWriter> before = o.store.append ? store.logged() : std::vector<LoggedWriter>{};
  const auto lost_before = o.store.append ? store.lostByTopic() : std::vector<std::pair<std::string, std::uint64_t>>{};
  const auto resume = [&](TopicSink& sink) {
    for (TopicPart& part : sink.parts) {
      for (const LoggedWriter& w : before)
        if (w.topic == part.topic) {
          part.seq.resume(w.writer_id, w.first_seq, w.last_seq);
          part.logged += w.rows;
        }
      for (const auto& [topic, lost] : lost_before)
        if (topic == part.topic) part.seq.resumeLost(lost);
    }
  };
  if (o.store.append) {
    std::uint64_t rows = 0;
    for (const LoggedWriter& w : before) rows += w.rows;
    std::fprintf(stderr, "grapple-logger: continuing %s (%llu samples logged before)\n", summary.log.c_str(),
                 static_cast<unsigned long long>(rows));
  }

  const std::unique_ptr<bus::Participant> participant = bus::Participant::open(o.participantOptions("logger"));
  Sinks sinks;
  const monitor::TopicEntry* gate = nullptr;  // contact_trace: created last, see waitForWriters
  for (const monitor::TopicEntry* e : entries) {
    if (e->name == bus::kContactTrace.name && !o.wait_writers.empty()) {
      gate = e;
      continue;
    }
    addSink(*participant, e, sinks);
    resume(*sinks.back());
  }
  if (!o.wait_writers.empty()) waitForWriters(o, stop, sinks, store);
  if (gate != nullptr) {
    addSink(*participant, gate, sinks);
    resume(*sinks.back());
  }
  std::size_t logged_topics = 0;
  for (const auto& sk : sinks) logged_topics += sk->parts.size();
  std::fprintf(stderr, "grapple-logger: logging %zu topics (%s, domain %d, run id '%s') to %s\n",
               logged_topics, info.vendor.c_str(), o.domain, o.run_id.c_str(), summary.log.c_str());

  participant::Heartbeat heartbeat(*participant, "logger");
  logUntilTheEnd(o, stop, sinks, store, summary, heartbeat);
  countTopics(sinks, summary);
  RunEnd end;
  end.stop_reason = summary.stop_reason;
  end.topics = summary.topics;
  end.end_wall_time = unixS();
  store.flush();
  summary.commits = store.commits();
  store.close(end);
  summary.wall_time_s = monotonicS() - start_mono;
  summary.cpu_time_s = cpuS() - start_cpu;
  return summary;
}

}  // namespace grapple::logger_node
