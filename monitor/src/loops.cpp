// The echo and hz loops over a SampleSource. They wake at least every 100 ms so Ctrl-C and
// --timeout are honoured while no sample arrives.
#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <ostream>

#include <fmt/format.h>

#include "grapple/monitor/cli.hpp"
#include "grapple/monitor/rate.hpp"
#include "grapple/monitor/yaml.hpp"

namespace grapple::monitor {
namespace {

constexpr double kPollS = 0.1;

// Rounded up: a deadline a few ulps away must still be a wait, or the loop spins on it.
std::chrono::nanoseconds toNs(double s) {
  return std::chrono::nanoseconds(static_cast<long long>(std::ceil(std::max(s, 0.0) * 1e9)));
}

void reportSilence(const Options& o, std::size_t got, RunContext& ctx) {
  ctx.err << fmt::format("grapple-monitor: no sample on {} for {} s (domain {}, run id '{}', {} "
                         "received)\n",
                         o.topic->name, *o.timeout_s, o.domain, o.run_id, got);
}

}  // namespace

int runEcho(SampleSource& source, const Options& o, RunContext& ctx) {
  const YamlOptions yaml{o.max_array};
  std::size_t received = 0;
  double last_s = ctx.now_s();
  Json sample;
  while (!ctx.stop.load()) {
    double wait_s = kPollS;
    if (o.timeout_s) wait_s = std::min(wait_s, last_s + *o.timeout_s - ctx.now_s());
    if (source.next(&sample, toNs(wait_s))) {
      last_s = ctx.now_s();
      const Json value = o.field ? o.field->select(sample) : sample;
      if (o.json) {
        ctx.out << value.dump() << '\n';
      } else {
        ctx.out << toYaml(value, yaml) << "---\n";
      }
      ctx.out.flush();  // a pipe reader (tests, grep) sees each sample when it arrives
      if (!ctx.out) return kExitOk;  // reader went away (`| head -1`): done, not an error
      ++received;
      if (o.count && received >= *o.count) return kExitOk;
    } else if (o.timeout_s && ctx.now_s() - last_s >= *o.timeout_s) {
      reportSilence(o, received, ctx);
      return kExitTimeout;
    }
  }
  return kExitOk;
}

int runHz(SampleSource& source, const Options& o, RunContext& ctx) {
  RateStats stats(o.window);
  std::size_t reports = 0;
  std::size_t received = 0;
  double last_s = ctx.now_s();
  double next_report_s = last_s + 1.0;
  while (!ctx.stop.load()) {
    double wait_s = std::min(kPollS, next_report_s - ctx.now_s());
    if (o.timeout_s) wait_s = std::min(wait_s, last_s + *o.timeout_s - ctx.now_s());
    if (source.next(nullptr, toNs(wait_s))) {
      last_s = ctx.now_s();
      stats.add(last_s);
      ++received;
    }
    const double now_s = ctx.now_s();
    if (now_s >= next_report_s) {
      next_report_s += 1.0;
      if (next_report_s <= now_s) next_report_s = now_s + 1.0;  // fell behind: do not burst
      const auto r = stats.report();
      if (stats.takeNewCount() > 0 && r) {
        if (o.json) {
          ctx.out << Json{{"topic", o.topic->name}, {"rate_hz", r->rate_hz},
                                    {"min_s", r->min_s},      {"max_s", r->max_s},
                                    {"std_s", r->std_s},      {"periods", r->window}}
                         .dump()
                  << '\n';
        } else {
          ctx.out << fmt::format("average rate: {:.3f}\n\tmin: {:.3f}s max: {:.3f}s std dev: "
                                 "{:.5f}s window: {}\n",
                                 r->rate_hz, r->min_s, r->max_s, r->std_s, r->window + 1);
        }
        ctx.out.flush();
        if (!ctx.out) return kExitOk;
        ++reports;
        if (o.count && reports >= *o.count) return kExitOk;
      }
    }
    if (o.timeout_s && now_s - last_s >= *o.timeout_s) {
      reportSilence(o, received, ctx);
      return kExitTimeout;
    }
  }
  return kExitOk;
}

}  // namespace grapple::monitor
