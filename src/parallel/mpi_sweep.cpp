#include "parallel/mpi_sweep.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "core/error.hpp"
#include "io/progress.hpp"
#include "parallel/sweep_units.hpp"

#ifdef SEGFLOW_HAVE_MPI
#include <mpi.h>
#endif

namespace segflow::parallel {

#ifndef SEGFLOW_HAVE_MPI

bool built_with_mpi() { return false; }

SweepTable run_sweep_mpi(const std::string&, const std::vector<Override>&, const std::vector<SweepAxis>&,
                         const ScaleRule&, int, bool) {
  throw InputError("segflow was built without MPI, so mpirun would run the whole sweep once per rank; "
                   "install OpenMPI (apt-get install libopenmpi-dev openmpi-bin) and rebuild, or run without mpirun");
}

#else

bool built_with_mpi() { return true; }

namespace {

constexpr int kTagResult = 1, kTagAssign = 2;
enum Status : std::int64_t { kOk = 0, kInternal = 1, kInput = 2 };

// What one unit sends back: its rows of the CSV and, per point, ok and IS for the plot.
struct UnitResult {
  std::int64_t unit = -1, status = kOk;
  std::string header, body, error;
  std::vector<std::uint8_t> ok;
  std::vector<double> IS;
};

void put(std::vector<char>& b, const void* p, std::size_t n) { b.insert(b.end(), (const char*)p, (const char*)p + n); }
void put_str(std::vector<char>& b, const std::string& s) {
  const std::int64_t n = static_cast<std::int64_t>(s.size());
  put(b, &n, sizeof n);
  put(b, s.data(), s.size());
}
struct Reader {
  const std::vector<char>& b;
  std::size_t at = 0;
  void get(void* p, std::size_t n) {
    if (at + n > b.size()) throw std::runtime_error("MPI sweep: truncated message");
    std::memcpy(p, b.data() + at, n);
    at += n;
  }
  std::int64_t i64() { std::int64_t v; get(&v, sizeof v); return v; }
  std::string str() { std::string s(static_cast<std::size_t>(i64()), '\0'); get(s.data(), s.size()); return s; }
};

std::vector<char> pack(const UnitResult& r) {
  std::vector<char> b;
  put(b, &r.unit, sizeof r.unit);
  put(b, &r.status, sizeof r.status);
  put_str(b, r.header);
  put_str(b, r.body);
  put_str(b, r.error);
  const std::int64_t n = static_cast<std::int64_t>(r.ok.size());
  put(b, &n, sizeof n);
  put(b, r.ok.data(), r.ok.size());
  put(b, r.IS.data(), r.IS.size() * sizeof(double));
  return b;
}
UnitResult unpack(const std::vector<char>& b) {
  Reader rd{b};
  UnitResult r;
  r.unit = rd.i64();
  r.status = rd.i64();
  r.header = rd.str();
  r.body = rd.str();
  r.error = rd.str();
  const auto n = static_cast<std::size_t>(rd.i64());
  r.ok.resize(n);
  r.IS.resize(n);
  rd.get(r.ok.data(), n);
  rd.get(r.IS.data(), n * sizeof(double));
  return r;
}

struct Job {
  const std::string& case_path;
  const std::vector<Override>& base;
  const ScaleRule& rule;
  int jobs;
  std::vector<SweepUnit> units;
};

// Runs one unit as a sub-grid sweep; every error becomes a status, never an escaping exception.
UnitResult run_unit(const Job& job, std::int64_t u) {
  UnitResult r;
  r.unit = u;
  try {
    const SweepResult s = run_sweep(job.case_path, job.base, job.units[u].axes, job.jobs, false, job.rule);
    const std::string csv = sweep_csv(s);
    const auto nl = csv.find('\n');
    r.header = csv.substr(0, nl + 1);
    r.body = csv.substr(nl + 1);
    for (const auto& p : s.points) {
      r.ok.push_back(p.ok);
      r.IS.push_back(p.ok ? p.result.IS_steady : NAN);
    }
  } catch (const InputError& e) {
    r.status = kInput;
    r.error = e.what();
  } catch (const std::exception& e) {
    r.status = kInternal;
    r.error = e.what();
  }
  return r;
}

// Waits for a non-blocking request without spinning a core (OpenMPI's blocking waits poll): the
// ranks share the machine's cores with the sweep's own threads.
void wait_gently(MPI_Request& req) {
  for (int done = 0;;) {
    MPI_Test(&req, &done, MPI_STATUS_IGNORE);
    if (done) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

void worker(const Job& job) {
  UnitResult r;  // unit -1: "ready"
  for (;;) {
    const std::vector<char> b = pack(r);
    MPI_Send(b.data(), static_cast<int>(b.size()), MPI_BYTE, 0, kTagResult, MPI_COMM_WORLD);
    std::int64_t u = -1;
    MPI_Request req;
    MPI_Irecv(&u, 1, MPI_INT64_T, 0, kTagAssign, MPI_COMM_WORLD, &req);
    wait_gently(req);
    if (u < 0) return;
    r = run_unit(job, u);
  }
}

// Rank 0: hands out units on demand (to the other ranks and to its own worker thread) and keeps
// every unit's result, in unit order.
std::vector<UnitResult> dispatch(const Job& job, int ranks, bool progress_bar) {
  const auto n = static_cast<std::int64_t>(job.units.size());
  std::vector<UnitResult> results(n);
  std::mutex m;
  std::int64_t next = 0, done = 0;
  bool stop = false;
  auto take = [&]() -> std::int64_t {
    std::lock_guard<std::mutex> lock(m);
    return (stop || next >= n) ? -1 : next++;
  };
  auto store = [&](UnitResult r) {
    std::lock_guard<std::mutex> lock(m);
    if (r.status != kOk) stop = true;  // hand out nothing more; running units finish
    ++done;
    results[r.unit] = std::move(r);
  };
  std::thread local([&] {
    for (std::int64_t u; (u = take()) >= 0;) store(run_unit(job, u));
  });
  ProgressBar bar("sweep", progress_bar);
  for (int stopped = 0; stopped < ranks - 1;) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &st);
    if (!flag) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      continue;
    }
    int count = 0;
    MPI_Get_count(&st, MPI_BYTE, &count);
    std::vector<char> b(static_cast<std::size_t>(count));
    MPI_Recv(b.data(), count, MPI_BYTE, st.MPI_SOURCE, kTagResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    UnitResult r = unpack(b);
    if (r.unit >= 0) store(std::move(r));
    std::int64_t u = take();
    if (u < 0) ++stopped;
    MPI_Send(&u, 1, MPI_INT64_T, st.MPI_SOURCE, kTagAssign, MPI_COMM_WORLD);
    std::lock_guard<std::mutex> lock(m);
    bar.update(static_cast<double>(done) / static_cast<double>(n), std::to_string(done) + "/" + std::to_string(n) + " units");
  }
  local.join();
  bar.finish();
  return results;
}

// The final barrier, waited for gently: every rank has sent and received all it will.
void final_barrier() {
  MPI_Request req;
  MPI_Ibarrier(MPI_COMM_WORLD, &req);
  wait_gently(req);
}

struct MpiSession {
  MpiSession() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    if (provided < MPI_THREAD_FUNNELED) MPI_Abort(MPI_COMM_WORLD, 1);
  }
  ~MpiSession() { MPI_Finalize(); }
};

}  // namespace

SweepTable run_sweep_mpi(const std::string& case_path, const std::vector<Override>& base,
                         const std::vector<SweepAxis>& axes, const ScaleRule& rule, int jobs, bool progress_bar) {
  const auto start = std::chrono::steady_clock::now();
  MpiSession session;
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  // Whole lines: the serial sweep continues each point from its neighbour along the last axis
  // (sweep_chains), so a unit must be a whole chain for the CSV to be the serial one digit for
  // digit. Balance is over lines, handed out on demand (as the threaded sweep's chains).
  Job job{case_path, base, rule, jobs, sweep_units(axes, 1)};
  SweepTable t;
  t.axes = axes;
  t.ranks = ranks;
  t.units = job.units.size();
  std::vector<UnitResult> res;
  try {  // a bug in the protocol itself must not leave ranks waiting: abort the whole job
    if (rank != 0) {
      worker(job);
    } else {
      res = dispatch(job, ranks, progress_bar);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "segflow sweep (rank %d): internal error: %s\n", rank, e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  if (rank != 0) {
    // Rank 0 alone reports and sets the job's exit status. A rank > 0 ending non-zero makes mpirun
    // kill the job, and under load that killed rank 0 after MPI_Finalize, before it printed its
    // error or wrote its CSV (MpiSweep.BadPointIsAnInputErrorWithNoOutput lost the message).
    final_barrier();
    t.root = false;
    return t;
  }
  std::string error;
  int status = 0;
  for (const auto& r : res)
    if (r.status != kOk) {  // the first failing unit in grid order, as the serial sweep would report
      error = r.error;
      status = r.status == kInput ? 2 : 1;
      break;
    }
  if (status == 0) {
    t.csv = res.front().header;
    t.periodic = t.csv.find(",IS_period_mean,") != std::string::npos;  // the units' sweep_csv header
    for (const auto& r : res) {
      t.csv += r.body;
      t.ok.insert(t.ok.end(), r.ok.begin(), r.ok.end());
      t.IS.insert(t.IS.end(), r.IS.begin(), r.IS.end());
    }
    for (auto ok : t.ok) t.failed += !ok;
  }
  final_barrier();
  if (status == 2) throw InputError(error);
  if (status == 1) throw std::runtime_error(error);
  t.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return t;
}

#endif

}  // namespace segflow::parallel
