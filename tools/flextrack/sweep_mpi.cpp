// flextrack sweep over MPI ranks (sweep_command.hpp). Compiled with MPI only when CMake found
// it (FLEXTRACK_WITH_MPI); otherwise sweepMpi says how to run without it.
//
// Protocol (tags below): every rank reads the study and validates it (the same deterministic
// plan everywhere, so no plan is sent); rank 0 prepares DIR and broadcasts the cases to run.
// Each worker rank sends a request (carrying the status of its previous case) and receives
// the next case index, or -1 to stop. Rank 0 answers on its main thread (the only thread that
// calls MPI: MPI_THREAD_FUNNELED) and runs cases itself on a second thread from the same
// dispenser. Case directories are written by the rank that ran them (DIR is on a file system
// all ranks share); rank 0 writes cases.csv when every rank has stopped.

#include "sweep_command.hpp"

#include <cstdlib>
#include <iostream>

#ifdef FLEXTRACK_WITH_MPI
#include <mpi.h>

#include <atomic>
#include <mutex>
#include <thread>
#include <vector>

#include "flextrack/common/errors.hpp"
#include "flextrack/study/study_sweep.hpp"
#endif

namespace flextrack::cli {

bool mpiLaunched() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS"}) {
    const char* s = std::getenv(v);
    if (s && std::atoi(s) > 1) return true;
  }
  return false;
}

#ifndef FLEXTRACK_WITH_MPI

int sweepMpi(const SweepArgs&) {
  std::cerr << "flextrack: error: started by mpirun with several ranks, but this flextrack was built without MPI: "
               "every rank would run the whole sweep. Rebuild with MPI (libopenmpi-dev, "
               "-DFLEXTRACK_WITH_MPI=ON), or run one process per shard (--shard I/N, then --merge DIR).\n";
  return 2;
}

#else

namespace {

constexpr int kTagRequest = 1, kTagCase = 2;
constexpr long kStop = -1;
/// Status carried by a request: the previous case's outcome.
constexpr long kNone = 0, kCaseOk = 1, kCaseFailed = 2;

/// Hands out the cases of `todo` one at a time (thread-safe).
class Dispenser {
 public:
  explicit Dispenser(const std::vector<std::size_t>& todo) : todo_(todo) {}
  long next() {
    const std::size_t k = next_++;
    return k < todo_.size() ? static_cast<long>(todo_[k]) : kStop;
  }

 private:
  const std::vector<std::size_t>& todo_;
  std::atomic<std::size_t> next_{0};
};

int runMaster(const SweepPlan& plan, const SweepArgs& a, const std::vector<std::size_t>& todo, int size) {
  std::vector<std::size_t> per_group(plan.groups.size(), 0);
  for (std::size_t i : todo) ++per_group[plan.group[i]];
  SweepProgress progress(todo.size(), !a.quiet);
  Dispenser cases(todo);
  // Rank 0's own cases: a second thread with its own model cache (no release: the counts per
  // group of a dynamic share are not known in advance).
  ModelCache local_models(plan, std::vector<std::size_t>(plan.groups.size(), 0));
  std::exception_ptr local_error;
  std::thread local([&] {
    try {
      for (long i; (i = cases.next()) != kStop;) progress.caseDone(runCase(plan, static_cast<std::size_t>(i), local_models, a.out));
    } catch (...) {
      local_error = std::current_exception();
    }
  });
  int running = size - 1;
  while (running > 0) {
    long status = kNone;
    MPI_Status st;
    MPI_Recv(&status, 1, MPI_LONG, MPI_ANY_SOURCE, kTagRequest, MPI_COMM_WORLD, &st);
    if (status != kNone) progress.caseDone(status == kCaseOk);
    long next = local_error ? kStop : cases.next();
    if (status < 0) next = kStop;  // the worker hit an output error
    MPI_Send(&next, 1, MPI_LONG, st.MPI_SOURCE, kTagCase, MPI_COMM_WORLD);
    if (next == kStop) --running;
  }
  local.join();
  progress.finish();
  if (local_error) std::rethrow_exception(local_error);
  return 0;
}

void runWorker(const SweepPlan& plan, const SweepArgs& a) {
  ModelCache models(plan, std::vector<std::size_t>(plan.groups.size(), 0));
  long status = kNone;
  for (;;) {
    MPI_Send(&status, 1, MPI_LONG, 0, kTagRequest, MPI_COMM_WORLD);
    long i = kStop;
    MPI_Recv(&i, 1, MPI_LONG, 0, kTagCase, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (i == kStop) return;
    try {
      status = runCase(plan, static_cast<std::size_t>(i), models, a.out) ? kCaseOk : kCaseFailed;
    } catch (const std::exception& e) {
      std::cerr << "flextrack: sweep failed on a worker rank: " << e.what() << "\n";
      status = -1;
    }
  }
}

}  // namespace

int sweepMpi(const SweepArgs& a) {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int code = 0;
  // Every rank validates (the same plan everywhere); the ranks agree on the outcome.
  std::string error;
  SweepPlan plan;
  int bad = 0;
  try {
    if (a.shard_count != 1) throw UsageError("--shard is for separate processes, not with mpirun");
    const Study study = loadStudy(a.study);
    plan = planSweep(study, a.jobs > 0 ? a.jobs : 1);
  } catch (const std::exception& e) {
    error = e.what();
    bad = dynamic_cast<const InputError*>(&e) || dynamic_cast<const UsageError*>(&e) ? 2 : 1;
  }
  int worst = 0;
  MPI_Allreduce(&bad, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (worst != 0) {
    if (rank == 0) std::cerr << "flextrack: error: " << (error.empty() ? "a rank could not read the study" : error) << "\n";
    MPI_Finalize();
    return worst;
  }
  // Rank 0 prepares DIR; the others learn the cases to run.
  std::vector<std::size_t> todo;
  long count = 0;
  if (rank == 0) {
    try {
      todo = prepareSweepDir(plan, a.out, shardCases(caseCount(plan.study), 0, 1), a.resume);
      std::cout << "study " << plan.study.path << ": " << caseCount(plan.study) << " cases, " << plan.groups.size()
                << " reduced model(s); " << todo.size() << " to run on " << size << " MPI ranks\n";
      // The study's plot columns are checked on the first case of each model, run here first
      // (runSweep does the same on one machine), before the ranks share out the others.
      if (!plan.study.plots.empty()) {
        const std::vector<std::size_t> mine = shardCases(caseCount(plan.study), 0, 1);
        const std::size_t first = firstCaseOfEachModelFirst(plan, mine, todo);
        SweepProgress quiet(first, false);
        runCasesThreaded(plan, {todo.begin(), todo.begin() + static_cast<long>(first)}, a.jobs, a.out, quiet);
        checkPlotColumns(plan, a.out, mine);
        todo.erase(todo.begin(), todo.begin() + static_cast<long>(first));
      }
      count = static_cast<long>(todo.size());
    } catch (const std::exception& e) {
      std::cerr << "flextrack: error: " << e.what() << "\n";
      count = -2;
    }
  }
  MPI_Bcast(&count, 1, MPI_LONG, 0, MPI_COMM_WORLD);
  if (count < 0) {
    MPI_Finalize();
    return 2;
  }
  try {
    if (rank == 0) runMaster(plan, a, todo, size);
    else runWorker(plan, a);
  } catch (const std::exception& e) {
    std::cerr << "flextrack: sweep failed: " << e.what() << "\n";
    code = 1;
  }
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0 && code == 0) {
    try {
      code = reportTable(writeSweepTable(plan.study, a.out, a.plots), plan.study, a);
    } catch (const std::exception& e) {
      std::cerr << "flextrack: error: " << e.what() << "\n";
      code = 2;
    }
  }
  MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
  MPI_Finalize();
  return code;
}

#endif

}  // namespace flextrack::cli
