#include "replay_node.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "grapple/mission_log/log_file.hpp"
#include "grapple/monitor/json.hpp"
#include "grapple/monitor/topic_table.hpp"

namespace grapple::replay_node {
namespace {

using Clock = std::chrono::steady_clock;

// One topic's writer, fed the logged JSON payload.
class TopicWriter {
 public:
  virtual ~TopicWriter() = default;
  virtual void write(const monitor::Json& payload, long long id) = 0;
  virtual int matchedReaders() const = 0;
  virtual bool waitForAcknowledgments(std::chrono::milliseconds timeout) = 0;
};

template <class T>
class TypedWriter final : public TopicWriter {
 public:
  TypedWriter(bus::Participant& p, const bus::Topic<T>& topic) : topic_(topic), w_(p.createWriter(topic)) {}
  void write(const monitor::Json& payload, long long id) override {
    try {
      monitor::fromJson(payload, sample_, std::string(topic_.name));
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("sample {} of {} does not read back: {}", id, topic_.name, e.what()));
    }
    w_->write(sample_);
  }
  int matchedReaders() const override { return w_->matchedReaders(); }
  bool waitForAcknowledgments(std::chrono::milliseconds timeout) override { return w_->waitForAcknowledgments(timeout); }

 private:
  bus::Topic<T> topic_;
  std::unique_ptr<bus::Writer<T>> w_;
  T sample_{};
};

// The plant's states go out as the plant sent them: each step's clock, robot and target state
// in one grapple/step_state sample (what the mission's participants and the logger read), and
// on their own topics for readers of those. Rows of the three topics may come in any order
// (older logs logged them as separate topics); a step is written once all three of it are in.
class StepAssembler {
 public:
  explicit StepAssembler(bus::Participant& p) : w_(p.createWriter(bus::kStepState)) {}
  static bool isPart(std::string_view topic) {
    return topic == bus::kClock.name || topic == bus::kRobotState.name || topic == bus::kTargetState.name;
  }
  // Takes one logged row of a part; returns true when it completed a step (written).
  bool add(std::string_view topic, const monitor::Json& payload, long long id) {
    try {
      if (topic == bus::kClock.name) {
        monitor::fromJson(payload, step_.step_clock, std::string(topic));
        have_clock_ = true;
      } else if (topic == bus::kRobotState.name) {
        monitor::fromJson(payload, step_.robot, std::string(topic));
        have_robot_ = true;
      } else {
        monitor::fromJson(payload, step_.target, std::string(topic));
        have_target_ = true;
      }
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("sample {} of {} does not read back: {}", id, topic, e.what()));
    }
    const std::uint64_t k = step_.robot.header.step;
    if (!(have_clock_ && have_robot_ && have_target_) || step_.step_clock.header.step != k ||
        step_.target.header.step != k || (written_ && k == last_step_))
      return false;
    step_.header = step_.robot.header;  // the plant stamps the three and the step alike
    w_->write(step_);
    written_ = true;
    last_step_ = k;
    return true;
  }
  bus::Writer<msg::StepState>& writer() { return *w_; }

 private:
  std::unique_ptr<bus::Writer<msg::StepState>> w_;
  msg::StepState step_{};
  bool have_clock_ = false, have_robot_ = false, have_target_ = false, written_ = false;
  std::uint64_t last_step_ = 0;
};

}  // namespace

RunSummary run(const NodeOptions& o, const std::atomic<bool>& stop) {
  const mission_log::LogFile log(o.log);  // a bad log fails before DDS
  // step_state is not a table of the log: it is assembled from the clock, robot_state and
  // target_state rows (all three are replayed when it is asked for by name).
  std::vector<const monitor::TopicEntry*> entries;
  bool assemble = o.topics.empty();
  if (o.topics.empty()) {
    // Not the heartbeats either: an old run's signs of life on the bus would speak for
    // participants that are gone (only when asked for by name).
    for (const monitor::TopicEntry& e : monitor::topicTable())
      if (e.name != bus::kStepState.name && e.name != bus::kHeartbeat.name) entries.push_back(&e);
  } else {
    for (const std::string& t : o.topics) {
      const monitor::TopicEntry& e = monitor::resolveTopic(t);
      if (e.name != bus::kStepState.name) {
        if (std::find(entries.begin(), entries.end(), &e) == entries.end()) entries.push_back(&e);
        continue;
      }
      assemble = true;
      for (const auto* part : {&bus::kClock.name, &bus::kRobotState.name, &bus::kTargetState.name}) {
        const monitor::TopicEntry& pe = monitor::resolveTopic(*part);
        if (std::find(entries.begin(), entries.end(), &pe) == entries.end()) entries.push_back(&pe);
      }
    }
  }
  const auto isPart = [&](std::string_view topic) { return assemble && StepAssembler::isPart(topic); };
  bus::ParticipantOptions po;
  po.vendor = o.vendor;
  po.domain = o.domain;
  po.run_id = o.run_id.empty() ? log.run().run_id : o.run_id;
  po.name = "replay";
  po.net = o.net;
  po.security = o.security;
  const std::unique_ptr<bus::Participant> participant = bus::Participant::open(po);
  std::map<std::string, std::unique_ptr<TopicWriter>, std::less<>> writers;
  for (const monitor::TopicEntry* e : entries) {
    monitor::visitTopic(*e, [&](const auto& topic) {
      using T = typename std::decay_t<decltype(topic)>::Message;
      writers.emplace(std::string(e->name), std::make_unique<TypedWriter<T>>(*participant, topic));
    });
  }
  std::optional<StepAssembler> steps;
  if (assemble) steps.emplace(*participant);
  if (o.wait_readers > 0) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(o.wait_s);
    // The state's readers, as the plant counts them: of step_state or of robot_state.
    const auto state_readers = [&] {
      const auto it = writers.find(bus::kRobotState.name);
      return steps->writer().matchedReaders() + (it != writers.end() ? it->second->matchedReaders() : 0);
    };
    while (steps && state_readers() < o.wait_readers && !stop) {
      if (Clock::now() > deadline)
        throw std::runtime_error(fmt::format("the state (step_state or robot_state): {} of {} reader(s) within {} s "
                                             "(--wait-readers, --wait-s)", state_readers(), o.wait_readers, o.wait_s));
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    for (auto& [name, w] : writers) {
      if (isPart(name)) continue;
      while (w->matchedReaders() < o.wait_readers && !stop) {
        if (Clock::now() > deadline)
          throw std::runtime_error(fmt::format("{}: {} of {} reader(s) within {} s (--wait-readers, --wait-s)", name,
                                               w->matchedReaders(), o.wait_readers, o.wait_s));
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
  }
  RunSummary s;
  const auto t0 = Clock::now();
  std::optional<double> first_arrival;
  std::vector<std::string_view> topics;
  for (const auto& [name, w] : writers) topics.push_back(name);
  log.forEachSample(topics, [&](const mission_log::SampleRow& row) {
    if (stop) return;
    if (!first_arrival) first_arrival = row.receive_wall_time;
    s.logged_span_s = row.receive_wall_time - *first_arrival;
    if (o.rate > 0.0) {  // the logged timing, scaled: a deadline per sample, never a drift
      std::this_thread::sleep_until(t0 + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(s.logged_span_s / o.rate)));
    }
    const auto it = writers.find(row.topic);
    const monitor::Json payload = monitor::Json::parse(row.payload);
    if (isPart(row.topic)) {
      if (steps->add(row.topic, payload, row.id)) {
        ++s.written[std::string(bus::kStepState.name)];
        ++s.total;
      }
      if (it->second->matchedReaders() == 0) return;  // as the plant: only for readers of its own
    }
    it->second->write(payload, row.id);
    ++s.written[it->first];
    ++s.total;
  });
  s.stopped = stop;
  // Every sample to every reader before the process ends (one budget for all writers).
  const auto deadline = Clock::now() + std::chrono::seconds(s.stopped ? 1 : 10);
  const auto left = [&] {
    return std::max(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()),
                    std::chrono::milliseconds(0));
  };
  for (auto& [name, w] : writers) s.acknowledged = w->waitForAcknowledgments(left()) && s.acknowledged;
  if (steps) s.acknowledged = steps->writer().waitForAcknowledgments(left()) && s.acknowledged;
  s.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return s;
}

nlohmann::ordered_json summaryJson(const RunSummary& s) {
  nlohmann::ordered_json j;
  j["samples_written"] = s.total;
  j["per_topic"] = s.written;
  j["wall_time_s"] = s.wall_time_s;
  j["logged_span_s"] = s.logged_span_s;
  j["acknowledged"] = s.acknowledged;
  j["stopped"] = s.stopped;
  return j;
}

}  // namespace grapple::replay_node
