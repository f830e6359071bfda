#include "replay_node.hpp"

#include <chrono>
#include <memory>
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

}  // namespace

RunSummary run(const NodeOptions& o, const std::atomic<bool>& stop) {
  const mission_log::LogFile log(o.log);  // a bad log fails before DDS
  std::vector<const monitor::TopicEntry*> entries;
  if (o.topics.empty()) {
    for (const monitor::TopicEntry& e : monitor::topicTable()) entries.push_back(&e);
  } else {
    for (const std::string& t : o.topics) entries.push_back(&monitor::resolveTopic(t));
  }
  bus::ParticipantOptions po;
  po.vendor = o.vendor;
  po.domain = o.domain;
  po.run_id = o.run_id.empty() ? log.run().run_id : o.run_id;
  po.name = "replay";
  const std::unique_ptr<bus::Participant> participant = bus::Participant::open(po);
  std::map<std::string, std::unique_ptr<TopicWriter>, std::less<>> writers;
  for (const monitor::TopicEntry* e : entries) {
    monitor::visitTopic(*e, [&](const auto& topic) {
      using T = typename std::decay_t<decltype(topic)>::Message;
      writers.emplace(std::string(e->name), std::make_unique<TypedWriter<T>>(*participant, topic));
    });
  }
  if (o.wait_readers > 0) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(o.wait_s);
    for (auto& [name, w] : writers) {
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
    it->second->write(monitor::Json::parse(row.payload), row.id);
    ++s.written[it->first];
    ++s.total;
  });
  s.stopped = stop;
  // Every sample to every reader before the process ends (one budget for all writers).
  const auto deadline = Clock::now() + std::chrono::seconds(s.stopped ? 1 : 10);
  for (auto& [name, w] : writers) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    s.acknowledged = w->waitForAcknowledgments(std::max(left, std::chrono::milliseconds(0))) && s.acknowledged;
  }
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
