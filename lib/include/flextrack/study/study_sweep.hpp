#pragma once
/// @file
/// Running a study (`flextrack sweep`, docs/studies.md): validate every case, group the cases
/// that share a reduced model, run them on a thread pool (or hand them out over MPI ranks or
/// shards, each process calling runCase), write each case atomically under DIR/cases/NNNN and
/// assemble DIR/cases.csv and the plots from the finished cases.
///
/// Output layout: DIR/study.json (the study, canonical: a resumed or merged sweep must be the
/// same study), DIR/cases/NNNN/{scene.json, summary.json, row.json[, history.csv]} (a case
/// directory is written as NNNN.tmp.PID and renamed, so one with the final name is complete),
/// DIR/cases.csv and DIR/plots/*.png once every case is done.

#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "flextrack/model/reduced_model.hpp"
#include "flextrack/algorithm/static_response.hpp"
#include "flextrack/study/study.hpp"

namespace flextrack {

/// Cases that share one ReducedModel: their ModelSpecs are equal in everything that defines
/// the model (both FE bodies, modes kept, damping, rails, wheels, gravity, nodal loads and
/// their time functions), compared by a 128-bit digest of that content. The rigid approach and
/// exit lengths of the rails are left out: they only bound where a wheel may run (a longer
/// rigid track changes no number of a run), and the shared model takes the longest of its cases.
struct ModelGroup {
  std::size_t first_case = 0;          ///< the case whose scene builds the model
  std::vector<double> approach, exit;  ///< per rail: the longest over the group's cases [m]
  std::size_t cases = 0;               ///< number of cases in the group
  /// Groups of one structure (FE model, modes kept and their kinds, rails, gravity) share
  /// its modes: the second and later models of it skip the eigen-solve (ReducedModel's
  /// structure_donor).
  std::size_t structure = 0;
};

/// A validated study: every case's scene read, and the cases grouped by model.
struct SweepPlan {
  Study study;
  std::vector<std::size_t> group;   ///< model group of each case
  std::vector<ModelGroup> groups;
  std::size_t structures = 0;       ///< distinct structures (eigen-solves) among the groups
  std::size_t width = 4;            ///< digits of a case directory name (0007)
};

/// Read every case's scene (on `jobs` threads) and group them by model.
/// @throws InputError for the first bad case (by index), naming the axis, value and case.
SweepPlan planSweep(const Study& study, int jobs);

/// The models of a sweep, built on first use and dropped when their last case is done.
/// Thread-safe; a model is const and shared by the threads that run its cases.
class ModelCache {
 public:
  /// @param cases_to_run number of cases of each group this process will run
  ModelCache(const SweepPlan& plan, std::vector<std::size_t> cases_to_run);
  /// The model of `group`; empty with `error` set if it could not be built.
  std::shared_ptr<const ReducedModel> acquire(std::size_t group, std::string& error);
  /// The static stiffness of `group`'s model (the influence lines of the DAF), shared by its
  /// cases: factorised by the first case that needs it. Empty before acquire() built the model.
  std::shared_ptr<const StaticStiffness> statics(std::size_t group);
  /// One case of `group` is done (the model is dropped after its last case).
  void release(std::size_t group);
  /// Models built so far (for reports and the reuse test).
  std::size_t built() const;
  /// Structure eigen-solves among them (the others took an earlier model's modes).
  std::size_t structureSolves() const;

 private:
  struct Entry {
    std::mutex mutex;
    std::shared_ptr<const ReducedModel> model;
    std::shared_ptr<const StaticStiffness> statics;  ///< of model
    std::string error;
    bool tried = false;
    std::size_t remaining = 0;
  };
  const SweepPlan& plan_;
  std::vector<std::unique_ptr<Entry>> entries_;
  mutable std::mutex count_mutex_;
  std::size_t built_ = 0, structure_solves_ = 0;
  /// Per structure: its first model, whose modes the later ones take (written under the
  /// structure's mutex, read under it until set).
  std::vector<std::shared_ptr<const ReducedModel>> donors_;
  std::vector<std::unique_ptr<std::mutex>> structure_mutex_;
};

/// "0007": the directory name of a case.
std::string caseDirName(const SweepPlan& plan, std::size_t index);

/// Run case `index` and write DIR/cases/NNNN atomically. A run that fails, or a model that
/// cannot be built, gives a case marked failed with its message (not an exception).
/// @return true if the case ran to completion.
/// @throws std::runtime_error on an output that cannot be written.
bool runCase(const SweepPlan& plan, std::size_t index, ModelCache& models, const std::string& dir);

/// Prepare DIR for the cases `mine` of the plan: write DIR/study.json (or check it is the same
/// study), remove a stale DIR/cases.csv and plots and this process's leftover temporary case
/// directories. @return the cases of `mine` that are not done yet.
/// @throws InputError if DIR holds another study, or (without `resume`) cases of `mine`.
std::vector<std::size_t> prepareSweepDir(const SweepPlan& plan, const std::string& dir,
                                         const std::vector<std::size_t>& mine, bool resume);

/// The cases of shard `shard` of `shards` (case i belongs to shard i mod shards).
std::vector<std::size_t> shardCases(std::size_t cases, std::size_t shard, std::size_t shards);

/// Progress of a sweep on stderr: a bar on a terminal, plain lines otherwise.
class SweepProgress {
 public:
  /// @param total cases to run; @param enabled false: print nothing
  SweepProgress(std::size_t total, bool enabled);
  void caseDone(bool ok);  ///< thread-safe
  void finish();

 private:
  void print(bool final);
  std::mutex mutex_;
  std::size_t total_, done_ = 0, failed_ = 0, last_step_ = 0, last_line_ = 0;  // last_line_: done_ + 1 when printed
  bool enabled_, tty_;
  double start_, last_print_ = -1;
};

/// Run `cases` on `jobs` threads (0: all cores). `after_case` (optional) is called after each
/// case is written, under no lock (the test hook that stops a sweep). With `first_wave` > 0 the
/// first `first_wave` cases run to the end before `after_first_wave` is called and the others
/// start (the models stay built in between); an exception from it stops the sweep there.
/// @return the number of failed cases. @throws std::runtime_error on an output error.
std::size_t runCasesThreaded(const SweepPlan& plan, const std::vector<std::size_t>& cases, int jobs,
                             const std::string& dir, SweepProgress& progress,
                             const std::function<void()>& after_case = {},
                             std::size_t* models_built = nullptr, std::size_t* structure_solves = nullptr,
                             std::size_t first_wave = 0, const std::function<void()>& after_first_wave = {});

/// Put the first case to run of each model group that has no finished case in `mine` at the
/// front of `todo`: once they are done, every kind of row the sweep writes is on disk (the
/// columns of a row depend on its model's scene: probes, vehicle, envelope). @return how many.
std::size_t firstCaseOfEachModelFirst(const SweepPlan& plan, const std::vector<std::size_t>& mine,
                                      std::vector<std::size_t>& todo);

/// Check the study's plot columns against the rows of the finished `cases` in DIR: each
/// column must be one those rows hold with a number ("X peak" stands for the pair "X max",
/// "X min"). Rows of failed cases do not count; with no successful row there is nothing to
/// check against and nothing is thrown.
/// @throws InputError naming plots[k].column, the nearest column and where the columns are.
void checkPlotColumns(const SweepPlan& plan, const std::string& dir, const std::vector<std::size_t>& cases);

/// How runSweep runs a study on this machine.
struct SweepOptions {
  std::string out;                  ///< the sweep directory DIR
  int jobs = 0;                     ///< threads (0: all cores)
  bool resume = false;              ///< run only the cases DIR does not hold yet
  std::size_t shard_index = 0, shard_count = 1;  ///< this process's shard (case i: i mod count)
  bool plots = true;                ///< draw DIR/plots (gnuplot) with the table
  bool progress = false;            ///< a progress display on stderr (SweepProgress)
  std::function<void()> after_case; ///< called after each case is written (a test hook)
};

/// What assembling the table found.
struct TableOutcome {
  std::size_t cases = 0, failed = 0;
  std::vector<std::size_t> missing;  ///< cases without a finished directory
  std::string table;                 ///< DIR/cases.csv, if written (no case missing)
  std::vector<std::string> plots;    ///< PNGs written
  /// DIR/envelope.csv (envelope.incomplete.csv with a failed case), the envelope along the deck
  /// over every case, and DIR/deck_acceleration.json, the governing case of the peak deck
  /// acceleration: written when the cases' scene has output.envelope ("" otherwise).
  std::string envelope, deck_acceleration;
  std::vector<std::string> notes;    ///< plots skipped and why
};

/// Assemble DIR/cases.csv from DIR/cases/*/row.json (rows by case index; the header is the
/// axis keys, then every column of the rows in order of first appearance) and draw the plots,
/// only if every case is done. @throws InputError if DIR/study.json is missing or another study.
TableOutcome writeSweepTable(const Study& study, const std::string& dir, bool plots = true);

/// What runSweep did.
struct SweepRun {
  std::vector<std::size_t> mine;   ///< this shard's cases
  std::vector<std::size_t> todo;   ///< of them, the ones run (not already in DIR)
  int threads = 1;
  std::size_t failed = 0, models_built = 0, structure_solves = 0;
  bool table_attempted = false;    ///< one shard (the whole study): the table was assembled
  TableOutcome table;              ///< its outcome, when attempted
};

/// A study's run on this machine, as `flextrack sweep` without MPI does it: prepare DIR for
/// this shard, run its missing cases on the thread pool, and, for a single shard, assemble
/// DIR/cases.csv and the plots. `before_cases` (optional) sees the plan's split before the
/// first case runs (the CLI prints it). @throws InputError for a DIR of another study;
/// std::runtime_error on an output error.
SweepRun runSweep(const SweepPlan& plan, const SweepOptions& options,
                  const std::function<void(const SweepRun&)>& before_cases = {});

/// Read DIR/study.json back (for --merge). @throws InputError if it is missing or bad.
Study loadSweepStudy(const std::string& dir);

}  // namespace flextrack
