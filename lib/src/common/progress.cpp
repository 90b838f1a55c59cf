#include "flextrack/common/progress.hpp"

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <mutex>

namespace flextrack {
namespace {

using Clock = std::chrono::steady_clock;

struct State {
  std::mutex mutex;
  ProgressSink sink;
  int depth = 0;
  std::string what;
  Clock::time_point start, last_report;
};

State& state() {
  static State s;
  return s;
}

double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

void emit(State& s, const std::string& text, Clock::time_point now) {
  char buf[32];
  std::snprintf(buf, sizeof buf, " [%.1f s]", seconds(s.start, now));
  s.last_report = now;
  s.sink(s.what + ": " + text + buf);
}

}  // namespace

void setProgressSink(ProgressSink sink) {
  State& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  s.sink = std::move(sink);
}

ProgressScope::ProgressScope(std::string what) {
  State& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  outer_ = s.depth++ == 0;
  if (outer_) {
    s.what = std::move(what);
    s.start = s.last_report = Clock::now();
  }
}

ProgressScope::~ProgressScope() {
  State& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  --s.depth;
  if (!outer_ || !s.sink) return;
  const Clock::time_point now = Clock::now();
  if (seconds(s.start, now) > 1.0) emit(s, "done, peak RSS " + formatBytes(peakRssBytes()), now);
}

void progressPhase(const std::string& phase) {
  State& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  if (!s.sink || s.depth == 0) return;
  const Clock::time_point now = Clock::now();
  if (seconds(s.start, now) > 1.0) emit(s, phase, now);
}

void progressTick(const std::function<std::string()>& detail) {
  State& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  if (!s.sink || s.depth == 0) return;
  const Clock::time_point now = Clock::now();
  if (seconds(s.start, now) > 1.0 && seconds(s.last_report, now) >= 5.0) emit(s, detail(), now);
}

double peakRssBytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return 1024.0 * static_cast<double>(u.ru_maxrss);  // Linux: kilobytes
}

std::string formatBytes(double bytes) {
  char buf[32];
  if (bytes >= 1e9) std::snprintf(buf, sizeof buf, "%.2f GB", bytes / 1e9);
  else std::snprintf(buf, sizeof buf, "%.0f MB", bytes / 1e6);
  return buf;
}

}  // namespace flextrack
