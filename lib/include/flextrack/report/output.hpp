#pragma once
/// @file
/// Output files of a run: DIR/history.csv (one row per output time), DIR/summary.json
/// (counters, maxima, terms used, completion flag) and an optional DIR/plot.png drawn by
/// gnuplot. Every file is written to FILE.tmp and renamed at the end, so a file with the
/// final name is always complete. Non-finite values are refused (nothing is written).

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "flextrack/report/envelope_output.hpp"
#include "flextrack/simulation/simulation.hpp"
#include "flextrack/simulation/window_recorder.hpp"  // WindowMetric

namespace flextrack {

/// Largest |value| of one history column and the time of its first occurrence, and its
/// signed maximum and minimum with theirs.
struct ColumnMaximum {
  std::string column;
  double abs_max = 0;
  double t = 0;  ///< [s]
  double max = 0, t_max = 0;  ///< largest value, first time [s]
  double min = 0, t_min = 0;  ///< smallest value, first time [s]
};

/// Maxima of every history column except the time column "t [s]" (t is column 0).
/// @throws std::invalid_argument if a row's size differs from the number of columns.
std::vector<ColumnMaximum> columnMaxima(const RunResult& result);

/// The WindowMetric of every column but t over the rows with t >= t_from; empty when fewer than
/// two rows lie in the window (an RMS needs an interval).
std::vector<WindowMetric> windowMetrics(const RunResult& result, double t_from);

/// What the caller adds to summary.json besides the RunResult (all optional).
struct SummaryExtra {
  std::string scene;                                        ///< scene file
  std::vector<std::pair<std::string, double>> numbers;     ///< "alpha", "omega1 [rad/s]", ...
  std::vector<std::pair<std::string, std::string>> texts;  ///< "structure", "vehicle", ...
  std::vector<std::pair<std::string, long long>> integers; ///< counts: "m1", "m2", "rigid_modes"
  std::vector<std::pair<std::string, bool>> flags;         ///< "moving_force"
  std::vector<std::string> probe_columns;  ///< probe columns to plot (one panel per unit)
  std::vector<std::string> force_columns;  ///< columns to plot as wheel forces
  std::vector<std::string> notes;          ///< appended to the run's notes (checks of the caller)
  std::string envelope;                    ///< the envelope file written ("envelope.csv"), if any
  /// output.window: peak and RMS of every column over t >= window_from (window_metrics.cpp);
  /// summary "window". Empty: no window.
  std::vector<WindowMetric> window;
  double window_from = 0;  ///< [s]
  double window_to = 0;    ///< [s], the last row's time
  /// The peak deck acceleration of the envelope against its limit (summary "deck_acceleration").
  std::optional<DeckAccelerationCheck> deck_acceleration;
};

/// Write `contents` to `path` atomically: path + ".tmp" then rename.
/// @throws std::runtime_error naming the file if it cannot be written.
void writeFileAtomic(const std::string& path, const std::string& contents);

/// Write the history: DIR/history.csv when result.ok, else DIR/history.incomplete.csv (the
/// rows up to the last good step); the other of the two names is removed so that a stale
/// complete history never sits next to a failed run. Header: the column names (with units).
/// Values: the shortest text that reads back to the same double (std::to_chars), so the file
/// holds the run's numbers exactly.
/// The directory is created if missing. @return the path written.
/// @throws std::invalid_argument on a non-finite value (naming row, time and column) or a row
///   of the wrong size; std::runtime_error if the file cannot be written.
std::string writeHistoryCsv(const std::string& dir, const RunResult& result);

/// The text of summary.json (writeSummaryJson): one JSON object, numbers as the shortest text
/// that reads back to the same double. For callers that want the summary without a file (the
/// Python module parses it). @throws std::invalid_argument on a non-finite number.
std::string summaryJsonText(const RunResult& result, const SummaryExtra& extra);

struct CaseEnvelope;  // case_envelope.hpp

/// The same from the run's envelope (rows, first and last time, the per-column maxima) instead
/// of its rows, for a run that kept none (a sweep case with an EnvelopeRecorder). The envelope
/// of the rows gives the text of summaryJsonText(result, extra).
std::string summaryJsonText(const RunResult& result, const SummaryExtra& extra, const CaseEnvelope& envelope);

/// Write DIR/summary.json: "complete", "message", steps and solver counters, wall and build
/// seconds, terms used, per-column maxima with times, velocity jumps, energy balance, notes,
/// and `extra`. @return the path written.
/// @throws std::invalid_argument on a non-finite number; std::runtime_error on I/O failure.
std::string writeSummaryJson(const std::string& dir, const RunResult& result,
                             const SummaryExtra& extra);
/// The same from the run's envelope (summaryJsonText(result, extra, envelope)).
std::string writeSummaryJson(const std::string& dir, const RunResult& result, const SummaryExtra& extra,
                             const CaseEnvelope& envelope);

/// True if a `gnuplot` executable is on PATH.
bool gnuplotAvailable();

/// Write DIR/plot.gp and run gnuplot on it to make DIR/plot.png: the `probe_columns`
/// (one panel per unit: [m], [rad], [m/s], ...) and `force_columns` (bottom panel) of `history_file` (a CSV in DIR, by file
/// name) against tau (or t when the tau column is all zero). Columns are named as in the
/// CSV header. @return the PNG path. @throws std::runtime_error if gnuplot is missing or
///   fails, or a column is not in the header; std::invalid_argument if both lists are empty.
std::string writePlot(const std::string& dir, const std::string& history_file,
                      const std::vector<std::string>& probe_columns,
                      const std::vector<std::string>& force_columns, const std::string& title);

}  // namespace flextrack
