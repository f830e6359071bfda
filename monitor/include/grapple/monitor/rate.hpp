// Rate statistics for `grapple-monitor hz`, as `ros2 topic hz` computes them: over a sliding
// window of the last N periods between arrival times, rate = 1 / mean period, with the
// period's min, max and (population) standard deviation.
#pragma once

#include <cstddef>
#include <deque>
#include <optional>

namespace grapple::monitor {

struct RateReport {
  double rate_hz = 0.0;    // 1 / mean period
  double mean_s = 0.0;     // mean period [s]
  double min_s = 0.0;      // shortest period in the window [s]
  double max_s = 0.0;      // longest [s]
  double std_s = 0.0;      // population standard deviation of the period [s]
  std::size_t window = 0;  // periods in the window
};

class RateStats {
 public:
  // window = the number of most recent periods kept (>= 1; 0 is treated as 1).
  explicit RateStats(std::size_t window);

  // One arrival at time t_s (seconds on any monotonic clock). A time earlier than the previous
  // one restarts the statistics (a clock jump must not produce negative periods). [allocates:
  // only until the window is full] [thread-compatible]
  void add(double t_s);

  // Statistics over the window; nullopt until two arrivals are known. [no alloc]
  std::optional<RateReport> report() const;

  // Arrivals since the last call (ros2 prints nothing new when no sample came in).
  std::size_t takeNewCount();

  void reset();

 private:
  std::size_t window_;
  std::deque<double> periods_s_;
  std::optional<double> last_t_s_;
  std::size_t new_count_ = 0;
};

}  // namespace grapple::monitor
