// Running the cases of a sweep on one machine (study_sweep.hpp): the sweep directory, shards,
// the thread pool and the progress display.

#include "flextrack/study/study_sweep.hpp"
#include "study/study_envelope.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <thread>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "flextrack/report/output.hpp"

namespace flextrack {

namespace {

namespace fs = std::filesystem;

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string duration(double s) {
  char buf[32];
  if (s < 90) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 5400) std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

/// Why the row file of case `index` cannot be read, or "" when it can: what writeSweepTable
/// reads of it (a JSON object with the case's index, its status and as many cells as columns,
/// all strings). A file cut short or written over by something outside the sweep fails here.
std::string unreadableRow(const fs::path& file, std::size_t index) {
  try {
    const nlohmann::json j = nlohmann::json::parse(readFile(file));
    if (!j.is_object() || j.value("index", static_cast<std::size_t>(-1)) != index || !j.at("status").is_string())
      return "it is not the row of case " + std::to_string(index);
    const auto cols = j.at("columns").get<std::vector<std::string>>();
    const auto cells = j.at("cells").get<std::vector<std::string>>();
    if (cols.size() != cells.size())
      return std::to_string(cols.size()) + " columns but " + std::to_string(cells.size()) + " cells";
  } catch (const nlohmann::json::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

std::vector<std::size_t> shardCases(std::size_t cases, std::size_t shard, std::size_t shards) {
  std::vector<std::size_t> out;
  for (std::size_t i = shard; i < cases; i += shards) out.push_back(i);
  return out;
}

std::vector<std::size_t> prepareSweepDir(const SweepPlan& plan, const std::string& dir,
                                         const std::vector<std::size_t>& mine, bool resume) {
  const fs::path root(dir);
  const fs::path study_file = root / "study.json";
  std::error_code ec;
  fs::create_directories(root / "cases", ec);
  if (ec) throw std::runtime_error(dir + ": cannot create the sweep directory (" + ec.message() + ")");
  if (fs::exists(study_file)) {
    const std::string on_disk = readFile(study_file);
    if (!sameCases(on_disk, plan.study.canonical))
      throw InputError(study_file.string(), "",
                       "holds another study than " + plan.study.path + ": choose another --out directory");
    // The same cases with other plots: the table and a later --merge draw the new ones.
    if (on_disk != plan.study.canonical) writeFileAtomic(study_file.string(), plan.study.canonical);
  } else {
    writeFileAtomic(study_file.string(), plan.study.canonical);
  }
  // Leftovers of an interrupted run of these cases (NNNN.tmp.PID of any process: a case
  // belongs to one shard, so no other running process owns them).
  std::set<std::string> names;
  for (std::size_t i : mine) names.insert(caseDirName(plan, i));
  for (const auto& e : fs::directory_iterator(root / "cases", ec)) {
    const std::string f = e.path().filename().string();
    const std::size_t dot = f.find(".tmp.");
    if (dot != std::string::npos && names.count(f.substr(0, dot))) fs::remove_all(e.path(), ec);
  }
  std::vector<std::size_t> todo;
  for (std::size_t i : mine) {
    const fs::path d = root / "cases" / caseDirName(plan, i);
    if (fs::exists(d / "row.json")) {
      if (!resume)
        throw InputError(dir, "cases/" + caseDirName(plan, i),
                         "this sweep directory already holds finished cases: --resume runs the missing ones, "
                         "or choose another --out directory");
      // A case whose row cannot be read is not done: it runs again (runCase replaces the directory).
      const std::string why = unreadableRow(d / "row.json", i);
      if (why.empty()) continue;
      std::cerr << "flextrack: warning: " << (d / "row.json").string() << ": cannot be read (" << why << "): case "
                << i << " runs again\n";
    }
    todo.push_back(i);
  }
  // A table or plots from before are stale until every case is done again.
  fs::remove(root / "cases.csv", ec);
  fs::remove_all(root / "plots", ec);
  detail::removeStudyEnvelope(root);
  return todo;
}

SweepProgress::SweepProgress(std::size_t total, bool enabled)
    : total_(total), enabled_(enabled), tty_(::isatty(2) != 0), start_(now()) {}

void SweepProgress::caseDone(bool ok) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  if (!ok) ++failed_;
  print(false);
}

void SweepProgress::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  print(true);
}

void SweepProgress::print(bool final) {
  if (!enabled_ || total_ == 0) return;
  if (final && !tty_ && last_line_ == done_ + 1) return;  // the last plain line already said it
  const double t = now() - start_;
  const double rate = t > 0 ? done_ / t : 0;
  const double left = rate > 0 ? (total_ - done_) / rate : 0;
  char stats[160];
  std::snprintf(stats, sizeof stats, "%zu/%zu cases%s, %.3g cases/s, %s %s", done_, total_,
                failed_ ? (", " + std::to_string(failed_) + " failed").c_str() : "", rate,
                final ? "took" : "about", final ? duration(t).c_str() : (duration(left) + " left").c_str());
  if (tty_) {
    if (!final && t - last_print_ < 0.1 && done_ < total_) return;
    const int width = 30;
    const int filled = static_cast<int>(std::lround(width * static_cast<double>(done_) / total_));
    std::fprintf(stderr, "\r[%s%s] %s\033[K%s", std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), stats, final ? "\n" : "");
  } else {
    // Plain lines: at every tenth of the cases (and at least every 30 s), and at the end.
    const std::size_t step = std::max<std::size_t>(1, total_ / 10);
    if (!final && done_ / step == last_step_ && done_ < total_ && t - last_print_ < 30) return;
    last_step_ = done_ / step;
    last_line_ = done_ + 1;
    std::fprintf(stderr, "flextrack sweep: %s\n", stats);
  }
  last_print_ = t;
  std::fflush(stderr);
}

std::size_t runCasesThreaded(const SweepPlan& plan, const std::vector<std::size_t>& cases, int jobs,
                             const std::string& dir, SweepProgress& progress,
                             const std::function<void()>& after_case, std::size_t* models_built,
                             std::size_t* structure_solves, std::size_t first_wave,
                             const std::function<void()>& after_first_wave) {
  std::vector<std::size_t> per_group(plan.groups.size(), 0);
  for (std::size_t i : cases) ++per_group[plan.group[i]];
  ModelCache models(plan, per_group);  // a model lives until its last case, over both waves
  std::atomic<std::size_t> next{0}, failed{0};
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  std::size_t end = 0;  // the cases [next, end) of the current wave
  auto work = [&] {
    for (std::size_t k; !stop && (k = next++) < end;) {
      try {
        const bool ok = runCase(plan, cases[k], models, dir);
        if (!ok) ++failed;
        progress.caseDone(ok);
        if (after_case) after_case();
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        stop = true;
      }
    }
  };
  if (jobs <= 0) jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  auto wave = [&](std::size_t from, std::size_t to) {
    next = from;
    end = to;
    const int nt = std::max(1, std::min<int>(jobs, static_cast<int>(to - from)));
    std::vector<std::thread> pool;
    for (int t = 1; t < nt; ++t) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
    if (error) std::rethrow_exception(error);
  };
  first_wave = std::min(first_wave, cases.size());
  if (first_wave > 0) {
    wave(0, first_wave);
    if (after_first_wave) after_first_wave();
  }
  wave(first_wave, cases.size());
  if (models_built) *models_built = models.built();
  if (structure_solves) *structure_solves = models.structureSolves();
  return failed;
}

std::size_t firstCaseOfEachModelFirst(const SweepPlan& plan, const std::vector<std::size_t>& mine,
                                      std::vector<std::size_t>& todo) {
  std::vector<bool> has_row(plan.groups.size(), false), chosen(plan.groups.size(), false);
  const std::set<std::size_t> pending(todo.begin(), todo.end());
  for (std::size_t i : mine)
    if (!pending.count(i)) has_row[plan.group[i]] = true;
  std::vector<std::size_t> first, rest;
  for (std::size_t i : todo) {
    const std::size_t g = plan.group[i];
    if (!has_row[g] && !chosen[g]) {
      chosen[g] = true;
      first.push_back(i);
    } else {
      rest.push_back(i);
    }
  }
  todo = first;
  todo.insert(todo.end(), rest.begin(), rest.end());
  return first.size();
}

SweepRun runSweep(const SweepPlan& plan, const SweepOptions& o,
                  const std::function<void(const SweepRun&)>& before_cases) {
  SweepRun run;
  const std::size_t n = caseCount(plan.study);
  run.mine = shardCases(n, o.shard_index, o.shard_count);
  run.todo = prepareSweepDir(plan, o.out, run.mine, o.resume);
  const int jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  run.threads = static_cast<int>(std::min<std::size_t>(jobs, std::max<std::size_t>(1, run.todo.size())));
  // A study plot names a column of the table: checked once a row of each model is on disk,
  // before the other cases run (a misspelt column is an input error, not a note at the end).
  std::size_t first_wave = 0;
  std::function<void()> check_plots;
  if (!plan.study.plots.empty()) {
    first_wave = firstCaseOfEachModelFirst(plan, run.mine, run.todo);
    check_plots = [&] { checkPlotColumns(plan, o.out, run.mine); };
    if (first_wave == 0) check_plots();  // resumed: a row of every model is there already
  }
  if (before_cases) before_cases(run);
  SweepProgress progress(run.todo.size(), o.progress);
  run.failed = runCasesThreaded(plan, run.todo, jobs, o.out, progress, o.after_case, &run.models_built,
                                &run.structure_solves, first_wave, check_plots);
  progress.finish();
  if (o.shard_count == 1) {
    run.table_attempted = true;
    run.table = writeSweepTable(plan.study, o.out, o.plots);
  }
  return run;
}

}  // namespace flextrack
