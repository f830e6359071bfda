#include "grapple/monitor/rate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace grapple::monitor {

RateStats::RateStats(std::size_t window) : window_(std::max<std::size_t>(window, 1)) {}

void RateStats::add(double t_s) {
  if (last_t_s_ && t_s < *last_t_s_) periods_s_.clear();  // clock went back: start over
  else if (last_t_s_) {
    periods_s_.push_back(t_s - *last_t_s_);
    if (periods_s_.size() > window_) periods_s_.pop_front();
  }
  last_t_s_ = t_s;
  ++new_count_;
}

std::optional<RateReport> RateStats::report() const {
  if (periods_s_.empty()) return std::nullopt;
  RateReport r;
  r.window = periods_s_.size();
  const double n = static_cast<double>(r.window);
  double sum = 0.0;
  r.min_s = std::numeric_limits<double>::infinity();
  r.max_s = -std::numeric_limits<double>::infinity();
  for (double p : periods_s_) {
    sum += p;
    r.min_s = std::min(r.min_s, p);
    r.max_s = std::max(r.max_s, p);
  }
  r.mean_s = sum / n;
  double ss = 0.0;  // two passes: the periods are nearly equal, a one-pass variance cancels
  for (double p : periods_s_) ss += (p - r.mean_s) * (p - r.mean_s);
  r.std_s = std::sqrt(ss / n);
  r.rate_hz = r.mean_s > 0.0 ? 1.0 / r.mean_s : std::numeric_limits<double>::infinity();
  return r;
}

std::size_t RateStats::takeNewCount() {
  const std::size_t n = new_count_;
  new_count_ = 0;
  return n;
}

void RateStats::reset() {
  periods_s_.clear();
  last_t_s_.reset();
  new_count_ = 0;
}

}  // namespace grapple::monitor
