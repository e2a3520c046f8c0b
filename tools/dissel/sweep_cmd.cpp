// dissel sweep: a manoeuvre over the product of axes (manoeuvres/sweep.h; docs/sweep.md), on
// this machine's threads, or on MPI ranks when the program is started by an MPI launcher
// (mpirun, srun). The ranks share one counter of the next case (an MPI window on rank 0,
// MPI_Fetch_and_op), so a rank that finishes early takes the next case: cases differ in
// cost. Each rank writes its cases' files; rank 0 gathers the table once all have finished.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "commands.h"
#include "dissel/core/error.h"
#include "dissel/report/sweep.h"

#ifdef DISSEL_HAVE_MPI
#include <mpi.h>
#endif

namespace dissel::cli {
namespace {

// True when an MPI launcher started this process (Open MPI's mpirun, PMI or PMIx as srun
// sets them, MPICH's Hydra). A plain start does not initialise MPI at all.
[[maybe_unused]] bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE", "MPI_LOCALNRANKS"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

// The MPI side of a sweep: initialised when launched by MPI, a single process otherwise.
class Ranks {
 public:
  Ranks() {
#ifdef DISSEL_HAVE_MPI
    if (!launched_by_mpi()) return;
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
    active_ = true;
    serialized_ = provided >= MPI_THREAD_SERIALIZED;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    MPI_Win_allocate(rank_ == 0 ? sizeof(long long) : 0, sizeof(long long), MPI_INFO_NULL, MPI_COMM_WORLD, &counter_,
                     &window_);
    if (rank_ == 0) {
      MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, window_);
      *counter_ = 0;
      MPI_Win_unlock(0, window_);
    }
    MPI_Barrier(MPI_COMM_WORLD);
#endif
  }
  ~Ranks() {
#ifdef DISSEL_HAVE_MPI
    if (!active_) return;
    MPI_Win_free(&window_);
    MPI_Finalize();
#endif
  }
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;

  bool active() const { return active_; }
  bool threads_allowed() const { return !active_ || serialized_; }
  int rank() const { return rank_; }
  int size() const { return size_; }

  // The next position of the dispatch order, across every rank.
  std::size_t next() {
#ifdef DISSEL_HAVE_MPI
    const long long one = 1;
    long long got = 0;
    MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, window_);
    MPI_Fetch_and_op(&one, &got, MPI_LONG_LONG, 0, 0, MPI_SUM, window_);
    MPI_Win_unlock(0, window_);
    return static_cast<std::size_t>(got);
#else
    return 0;
#endif
  }

  void barrier() {
#ifdef DISSEL_HAVE_MPI
    if (active_) MPI_Barrier(MPI_COMM_WORLD);
#endif
  }

  // The lowest rank for which `failed` holds (size() if none).
  int lowest_failing(bool failed) {
    int lowest = failed ? rank_ : size_;
#ifdef DISSEL_HAVE_MPI
    if (active_) MPI_Allreduce(MPI_IN_PLACE, &lowest, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
#endif
    return lowest;
  }

  // The counts summed over the ranks, on every rank.
  SweepCounts sum(SweepCounts c) {
#ifdef DISSEL_HAVE_MPI
    if (active_) {
      unsigned long long v[3] = {c.computed, c.reused, c.failed};
      MPI_Allreduce(MPI_IN_PLACE, v, 3, MPI_UNSIGNED_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
      c.computed = v[0], c.reused = v[1], c.failed = v[2];
    }
#endif
    return c;
  }

  // Rank 0's value, on every rank.
  int broadcast(int value) {
#ifdef DISSEL_HAVE_MPI
    if (active_) MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
    return value;
  }

  // A fault on one rank alone (a case file that cannot be written) would leave the others
  // waiting at the next barrier: the whole run stops, with the message.
  [[noreturn]] void abort(const std::string& message) {
    std::cerr << "dissel: rank " << rank_ << ": " << message << "\n";
#ifdef DISSEL_HAVE_MPI
    MPI_Abort(MPI_COMM_WORLD, 1);
#endif
    std::exit(1);
  }

 private:
  bool active_ = false, serialized_ = false;
  int rank_ = 0, size_ = 1;
#ifdef DISSEL_HAVE_MPI
  long long* counter_ = nullptr;
  MPI_Win window_ = MPI_WIN_NULL;
#endif
};

}  // namespace

void register_sweep_commands(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions) {
  auto* sub = app.add_subcommand(
      "sweep", "A turning circle or zigzag over the product of axes (speed, rudder, ship-file values): sweep.csv, "
               "sweep.json and one file per case; resumable; on threads, or on MPI ranks under mpirun or srun");
  auto path = std::make_shared<std::string>();
  auto out_dir = std::make_shared<std::string>();
  auto threads = std::make_shared<int>(0);
  auto json = std::make_shared<bool>(false);
  auto quiet = std::make_shared<bool>(false);
  sub->add_option("SWEEP", *path, "Sweep file (JSON; docs/sweep.md)")->required();
  sub->add_option("--out", *out_dir, "Folder for sweep.csv, sweep.json and cases/ (a second run resumes there)")
      ->required();
  sub->add_option("--threads", *threads,
                  "Worker threads per process (default: the machine's cores without MPI, 1 per MPI rank)")
      ->check(CLI::Range(1, 1024));
  sub->add_flag("--json", *json, "Machine-readable summary on stdout");
  sub->add_flag("--quiet", *quiet, "No line per case on stderr");
  actions.emplace_back(sub, [=]() {
    Ranks ranks;
    // Every rank reads and checks the sweep (the same files, so the same outcome); only the
    // lowest failing rank reports, the others leave quietly with the same exit code.
    SweepPlan plan;
    {
      std::exception_ptr error;
      try {
        plan = read_sweep(*path);
      } catch (...) {
        error = std::current_exception();
      }
      const int lowest = ranks.lowest_failing(error != nullptr);
      if (lowest < ranks.size()) {
        if (lowest == ranks.rank()) std::rethrow_exception(error);
        return 2;
      }
    }
    int workers = *threads;
    if (workers == 0) workers = ranks.size() > 1 ? 1 : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (workers > 1 && !ranks.threads_allowed()) {
      if (ranks.rank() == 0) std::cerr << "dissel sweep: this MPI has no MPI_THREAD_SERIALIZED; one thread per rank\n";
      workers = 1;
    }
    SweepRunOptions options;
    options.threads = workers;
    if (ranks.active()) options.next = [&ranks]() { return ranks.next(); };
    const std::string prefix = ranks.size() > 1 ? "dissel sweep [rank " + std::to_string(ranks.rank()) + "]: " : "dissel sweep: ";
    // One write(2) per line: the ranks share the terminal or pipe, and a write of up to
    // PIPE_BUF bytes to a pipe is not interleaved with another's (std::cerr writes each << apart).
    if (!*quiet)
      options.progress = [prefix](const std::string& line) {
        const std::string text = prefix + line + "\n";
        for (std::size_t done = 0; done < text.size();) {
          const ssize_t n = ::write(STDERR_FILENO, text.data() + done, text.size() - done);
          if (n <= 0) break;
          done += std::size_t(n);
        }
      };
    SweepCounts counts;
    try {
      // Rank 0 makes the folders (and says why it cannot) before the others write into them.
      if (ranks.rank() == 0) {
        std::error_code ec;
        std::filesystem::create_directories(std::filesystem::path(*out_dir) / "cases", ec);
        if (ec) throw InputError(*out_dir, "", "a folder that can be created", ec.message());
      }
      ranks.barrier();
      counts = run_sweep_cases(plan, *out_dir, options);
    } catch (const std::exception& e) {
      if (ranks.size() > 1) ranks.abort(e.what());
      throw;
    }
    counts = ranks.sum(counts);
    ranks.barrier();  // every case file is written
    int code = 0;
    if (ranks.rank() == 0) {
      SweepCounts table;
      try {
        table = write_sweep_tables(plan, *out_dir);
      } catch (const std::exception& e) {
        if (ranks.size() > 1) ranks.abort(e.what());
        throw;
      }
      const std::string csv = *out_dir + "/sweep.csv";
      if (*json) {
        std::cout << nlohmann::json{{"sweep", plan.source},
                                    {"cases_total", plan.cases.size()},
                                    {"cases_failed", table.failed},
                                    {"computed", counts.computed},
                                    {"reused", counts.reused},
                                    {"processes", ranks.size()},
                                    {"threads_per_process", workers},
                                    {"table", csv},
                                    {"summary", *out_dir + "/sweep.json"}}
                         .dump(2)
                  << "\n";
      } else {
        std::cout << "Sweep " << plan.source << ": " << plan.manoeuvre << ", " << plan.cases.size() << " cases on "
                  << ranks.size() << (ranks.size() == 1 ? " process" : " processes") << " x " << workers
                  << (workers == 1 ? " thread" : " threads") << ": " << counts.computed << " computed, " << counts.reused
                  << " reused (stored), " << table.failed << " failed\n"
                  << "  table: " << csv << "\n";
      }
      if (table.failed > 0) {
        std::cerr << "dissel: " << table.failed << " of " << plan.cases.size()
                  << " cases failed; each error is in " << csv << " and the case's file\n";
        code = 4;
      }
    }
    return ranks.broadcast(code);
  });
}

}  // namespace dissel::cli
