#pragma once
/// @file
/// Progress lines for long builds (the body-1 eigen-solve of a large model) and the process's
/// peak memory. The library reports nothing unless the application sets a sink (the CLI sends
/// the lines to stderr); a build shorter than a second reports nothing at all.

#include <functional>
#include <string>

namespace flextrack {

/// Receives one line per report, e.g. "build: Lanczos, 120 solves [12.3 s]".
using ProgressSink = std::function<void(const std::string& line)>;

/// Set (or, with an empty function, clear) the process-wide progress sink.
void setProgressSink(ProgressSink sink);

/// Times one build: phases reported inside its lifetime are timed from its construction.
/// Nested scopes share the outermost one's clock. When the outermost scope ends after more
/// than a second, a final line gives the total time and the peak RSS.
class ProgressScope {
 public:
  explicit ProgressScope(std::string what);
  ~ProgressScope();
  ProgressScope(const ProgressScope&) = delete;
  ProgressScope& operator=(const ProgressScope&) = delete;

 private:
  bool outer_ = false;
};

/// A phase starts: reported (with the time since the outermost scope began) once the build
/// has run for more than a second.
void progressPhase(const std::string& phase);

/// Inside a long phase (called often, e.g. per Lanczos solve): reported at most every 5 s and
/// only after the first second. `detail` is built only when a line is due.
void progressTick(const std::function<std::string()>& detail);

/// Peak resident set size of this process so far [bytes] (getrusage ru_maxrss).
double peakRssBytes();

/// "1.23 GB" / "456 MB": a byte count for reports.
std::string formatBytes(double bytes);

}  // namespace flextrack
