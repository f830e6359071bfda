// The bus side of grapple-monitor: opens a participant, makes a reader with the topic's own
// QoS profile (so transient-local plans and reliable states match), runs the command.
#include <chrono>
#include <iostream>

#include "grapple/monitor/cli.hpp"
#include "grapple/monitor/json.hpp"

namespace grapple::monitor {
namespace {

template <class T>
class BusSource final : public SampleSource {
 public:
  BusSource(bus::Participant& p, const bus::Topic<T>& topic) : reader_(p.createReader(topic)) {}
  bool next(Json* out, std::chrono::nanoseconds timeout) override {
    if (!reader_->take(sample_, timeout)) return false;
    if (out != nullptr) *out = toJson(sample_);
    return true;
  }

 private:
  std::unique_ptr<bus::Reader<T>> reader_;
  T sample_{};  // reused: take() grows its sequences only when needed
};

std::string oneLine(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

constexpr double kDefaultDiscoveryS = 2.0;

}  // namespace

int runCommand(const Options& o, RunContext& ctx) {
  bus::ParticipantOptions po;
  po.vendor = bus::parseVendor(o.vendor);
  po.domain = o.domain;
  po.run_id = o.run_id;
  po.name = "monitor";
  po.net = o.net;
  po.security = o.security;
  if (o.print_dds_config) {
    ctx.out << bus::ddsConfig(po) << "\n";
    return kExitOk;
  }
  const std::unique_ptr<bus::Participant> participant = bus::Participant::open(po);

  if (o.command == Command::kList || o.command == Command::kInfo) {
    const double settle_s = o.timeout_s.value_or(kDefaultDiscoveryS);
    const auto settle = std::chrono::milliseconds(static_cast<long long>(settle_s * 1e3));
    const std::vector<bus::TopicInfo> topics =
        filterByRun(participant->discoverTopics(settle), o.run_id);
    if (o.command == Command::kList) {
      if (topics.empty()) {
        ctx.err << "grapple-monitor: no topics seen on domain " << o.domain
                << (o.run_id.empty() ? "" : " run id '" + o.run_id + "'") << " within "
                << settle_s << " s\n";
        return kExitTimeout;
      }
      printList(topics, o.json, ctx.out);
      return kExitOk;
    }
    const bus::TopicInfo* seen = nullptr;
    for (const bus::TopicInfo& t : topics) {
      if (t.name == o.topic->name) seen = &t;
    }
    printInfo(*o.topic, seen, o.json, ctx.out);
    if (seen == nullptr) {
      ctx.err << "grapple-monitor: no endpoint of " << o.topic->name << " seen on domain "
              << o.domain << " within " << settle_s << " s\n";
      return kExitTimeout;
    }
    return kExitOk;
  }

  return visitTopic(*o.topic, [&](const auto& topic) {
    using T = typename std::decay_t<decltype(topic)>::Message;
    BusSource<T> source(*participant, topic);
    return o.command == Command::kEcho ? runEcho(source, o, ctx) : runHz(source, o, ctx);
  });
}

int monitorMain(int argc, const char* const* argv, const std::atomic<bool>& stop) {
  auto parsed = parseCommandLine(argc, argv, std::cout, std::cerr);
  if (const int* code = std::get_if<int>(&parsed)) return *code;
  RunContext ctx{std::cout, std::cerr, stop, [] {
                   return std::chrono::duration<double>(
                              std::chrono::steady_clock::now().time_since_epoch())
                       .count();
                 }};
  try {
    return runCommand(std::get<Options>(parsed), ctx);
  } catch (const std::exception& e) {  // BusError, FieldError on a real sample, ...
    std::cout.flush();
    std::cerr << "grapple-monitor: error: " << oneLine(e.what()) << "\n";
    return kExitUsage;
  }
}

}  // namespace grapple::monitor
