// liftoff sweep CASE --set NAME=lo:hi:step|v1,v2 [--set ...] [--zip] [-o DIR] [--jobs N] [--nx --ny]
// liftoff sweep CASE --monte-carlo N --vary NAME=normal(m,s)|uniform(a,b) [--vary ...] [--seed S]
// Parameter studies (docs/sweep.md): each point is one take-off computation (solver/sweep.hpp:
// compute_sweep_point); the table DIR/sweep.csv + DIR/sweep.json is rewritten as each point ends
// and a rerun resumes it. Points run in this process (--jobs 1), in worker processes (--jobs N:
// this executable started once per worker through posix_spawn with the hidden `sweep-point --serve`
// subcommand, each serving many points over a pipe; no fork()
// after Kokkos/OpenMP started), or over MPI ranks (mpirun -np N, when built with MPI).
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

#if LIFTOFF_HAVE_MPI
#include <mpi.h>
#endif

#include "apps/commands.hpp"
#include "render/plot.hpp"
#include "solver/case_io.hpp"
#include "solver/error.hpp"
#include "solver/sweep.hpp"

extern char** environ;

namespace liftoff::app {

namespace {

struct SweepOptions {
  std::string input, output_dir;
  std::vector<std::string> set, vary;
  bool zip = false, resume = false, fresh = false, mpi = false, dynamic = false, no_plots = false;
  int jobs = 1, nx = 0, ny = 0, monte_carlo = 0, steps = 12;
  unsigned long long seed = 1;
  double criterion = 0.01, max_speed = 0.0, startup_ms = 0.0;
  std::vector<std::string> history;  ///< --history: two values of the first field (dynamic)
};

struct PointOptions {
  std::string case_file, result_file;
  bool dynamic = false, serve = false;
  int steps = 12;
  double criterion = 0.01, max_speed = 0.0;
};

std::string g17(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

std::string describe(const SweepRun& run, int i) {
  std::string s;
  for (size_t c = 0; c < run.columns().size(); ++c)
    s += (c ? " " : "") + run.columns()[c] + "=" + run.points()[i][c];
  return s;
}

void report(const SweepRun& run, const SweepPointResult& r, int done, int total) {
  if (r.status == "ok")
    std::printf("[%d/%d] %s: TOV %.4f m/s, take-off fly height %.3f nm (%.2f s)\n", done, total,
                describe(run, r.index).c_str(), r.take_off_velocity_m_s, r.take_off_fly_height_m * 1e9,
                r.wall_time_s);
  else
    std::printf("[%d/%d] %s: %s: %s\n", done, total, describe(run, r.index).c_str(), r.status.c_str(),
                r.message.c_str());
  std::fflush(stdout);
}

// ---------------------------------------------------------------- worker processes

/// A worker process (`liftoff sweep-point --serve`): it reads "CASE<TAB>RESULT" lines on its
/// standard input, computes each point, writes its result JSON and answers "done" on fd 3. One
/// worker serves many points, so a point does not pay for a process start (about 0.07 s of
/// dynamic loading here) and the solver set-up of a fresh process.
struct Worker {
  pid_t pid = -1;
  int to = -1, from = -1;  // task pipe (our end) and answer pipe (our end)
  int point = -1;          // the point it computes, -1 when idle
  std::string buffer;      // answer text not yet consumed
  std::string log;
};

/// Starts a worker; false (with `why`) if the process or its pipes cannot be made.
bool start_worker(Worker& w, const std::vector<std::string>& args, char* const* envp, std::string& why) {
  int task[2], answer[2];
  if (pipe2(task, O_CLOEXEC) != 0) {
    why = std::string("pipe: ") + std::strerror(errno);
    return false;
  }
  if (pipe2(answer, O_CLOEXEC) != 0) {
    why = std::string("pipe: ") + std::strerror(errno);
    close(task[0]);
    close(task[1]);
    return false;
  }
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (auto& x : a) argv.push_back(x.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, task[0], 0);
  posix_spawn_file_actions_adddup2(&fa, answer[1], 3);
  posix_spawn_file_actions_addopen(&fa, 1, w.log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, "/proc/self/exe", &fa, nullptr, argv.data(), envp);
  posix_spawn_file_actions_destroy(&fa);
  close(task[0]);
  close(answer[1]);
  if (rc != 0) {
    why = std::string("cannot start a worker process: ") + std::strerror(rc);
    close(task[1]);
    close(answer[0]);
    return false;
  }
  w.pid = pid;
  w.to = task[1];
  w.from = answer[0];
  w.point = -1;
  w.buffer.clear();
  return true;
}

/// The last non-empty line of a file (a worker's log: why it stopped).
std::string last_line(const std::string& path) {
  std::ifstream lf(path);
  std::string line, tail;
  while (std::getline(lf, line))
    if (!line.empty()) tail = line;
  return tail;
}

/// Runs the pending points on `jobs` worker processes, each computing one point at a time from
/// a case file in DIR/work/ and writing its result JSON there; a worker that dies is replaced.
void run_with_workers(SweepRun& run, const SweepOptions& o, int jobs) {
  const std::string work = run.dir() + "/work";
  std::filesystem::create_directories(work);
  // threads per worker: jobs x threads <= the thread budget (OMP_NUM_THREADS, else the cores)
  int budget = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (const char* e = std::getenv("OMP_NUM_THREADS"); e && std::atoi(e) > 0) budget = std::atoi(e);
  const int threads = std::max(1, budget / jobs);
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "OMP_NUM_THREADS=", 16) != 0) env.emplace_back(*e);
  env.push_back("OMP_NUM_THREADS=" + std::to_string(threads));
  std::vector<char*> envp;
  for (auto& s : env) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::printf("%d worker processes, %d OpenMP thread%s each\n", jobs, threads, threads == 1 ? "" : "s");
  std::vector<std::string> args = {"liftoff", "sweep-point", "--serve", "--criterion", g17(o.criterion),
                                   "--steps", std::to_string(o.steps), "--max-speed", g17(o.max_speed)};
  if (o.dynamic) args.push_back("--dynamic");
  // A worker that dies must not take this process with it through a write to its pipe.
  struct sigaction ignore {}, old {};
  ignore.sa_handler = SIG_IGN;
  sigaction(SIGPIPE, &ignore, &old);

  const std::vector<int> pending = run.pending();
  const int total = static_cast<int>(run.points().size());
  int done = total - static_cast<int>(pending.size());
  std::map<int, std::chrono::steady_clock::time_point> started;
  size_t next = 0;
  auto file = [&](int i, const char* ext) { return work + "/point_" + std::to_string(i) + ext; };
  auto failed = [&](int i, const std::string& msg) {
    SweepPointResult r;
    r.index = i;
    r.status = "failed";
    r.message = msg;
    r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started[i]).count();
    return r;
  };
  auto finish = [&](const SweepPointResult& r) {
    run.record(r);
    report(run, r, ++done, total);
  };
  bool lost_point = false;
  std::vector<Worker> workers(jobs);
  for (int k = 0; k < jobs; ++k) workers[k].log = work + "/worker_" + std::to_string(k) + ".log";
  // Closes w's pipes and waits for it; returns its wait status.
  auto stop = [&](Worker& w) {
    if (w.to >= 0) close(w.to);
    if (w.from >= 0) close(w.from);
    w.to = w.from = -1;
    int st = 0;
    if (w.pid > 0) waitpid(w.pid, &st, 0);
    w.pid = -1;
    return st;
  };
  // The result of w's point, read from its JSON (or a failure naming what the worker said).
  auto collect = [&](Worker& w, const std::string& why_gone) {
    const int i = w.point;
    w.point = -1;
    SweepPointResult r;
    bool have = false;
    try {
      std::ifstream f(file(i, ".json"));
      if (f) {
        nlohmann::json j;
        f >> j;
        r = point_result_from_json(j);
        r.index = i;
        have = true;
      }
    } catch (const std::exception&) {
      have = false;
    }
    if (!have) {
      lost_point = true;
      const std::string tail = last_line(w.log);
      r = failed(i, "the worker process ended without a result (" + why_gone + ")" +
                        (tail.empty() ? std::string() : ": " + tail));
    }
    finish(r);
    if (have) {
      std::filesystem::remove(file(i, ".toml"));
      std::filesystem::remove(file(i, ".json"));
    }
  };
  // Hands the next pending point to an idle worker (starting the worker if needed).
  auto assign = [&](Worker& w) {
    while (next < pending.size()) {
      const int i = pending[next++];
      started[i] = std::chrono::steady_clock::now();
      Case c;
      try {
        c = run.case_for(i);
      } catch (const std::exception& e) {
        finish(failed(i, e.what()));
        continue;
      }
      write_file_atomic(file(i, ".toml"), write_case_toml(c));
      std::filesystem::remove(file(i, ".json"));
      std::string why;
      if (w.pid <= 0 && !start_worker(w, args, envp.data(), why)) {
        finish(failed(i, why));
        continue;
      }
      const std::string line = file(i, ".toml") + "\t" + file(i, ".json") + "\n";
      w.point = i;
      if (write(w.to, line.data(), line.size()) != static_cast<ssize_t>(line.size())) {
        stop(w);  // the worker is gone: record the point as failed, start another for the next
        collect(w, "it could not take the point");
        continue;
      }
      return;
    }
  };
  for (Worker& w : workers) assign(w);
  for (;;) {
    std::vector<pollfd> fds;
    std::vector<int> owner;
    for (int k = 0; k < jobs; ++k)
      if (workers[k].point >= 0) {
        fds.push_back({workers[k].from, POLLIN, 0});
        owner.push_back(k);
      }
    if (fds.empty()) break;
    if (poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw Error(std::string("poll: ") + std::strerror(errno));
    }
    for (size_t f = 0; f < fds.size(); ++f) {
      if (!(fds[f].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      Worker& w = workers[owner[f]];
      char buf[256];
      const ssize_t n = read(w.from, buf, sizeof buf);
      if (n > 0) {
        w.buffer.append(buf, static_cast<size_t>(n));
        if (w.buffer.find('\n') == std::string::npos) continue;
        w.buffer.clear();
        collect(w, "");
        assign(w);
        continue;
      }
      // The answer pipe closed: the worker is gone.
      const int st = stop(w);
      const std::string why = WIFSIGNALED(st) ? "killed by signal " + std::to_string(WTERMSIG(st))
                                              : "exit status " + std::to_string(WEXITSTATUS(st));
      collect(w, why);
      assign(w);
    }
  }
  for (Worker& w : workers) stop(w);
  sigaction(SIGPIPE, &old, nullptr);
  std::error_code ec;
  if (!lost_point) {  // the workers' logs matter only where a point was lost with its worker
    for (Worker& w : workers) std::filesystem::remove(w.log, ec);
  }
  std::filesystem::remove(work, ec);  // only when empty: failed points keep their case and log
}

// ---------------------------------------------------------------- MPI

bool mpi_requested(const SweepOptions& o) {
  if (o.mpi) return true;
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* e = std::getenv(v); e && std::atoi(e) > 1) return true;
  return false;
}

#if LIFTOFF_HAVE_MPI
/// Static round-robin over the ranks; rank 0 computes its share too and records every result.
int run_with_mpi(const SweepSpec& spec, const Case& base, const std::string& dir, SweepRun::Resume resume,
                 bool& is_root) {
  int inited = 0;
  MPI_Initialized(&inited);
  if (!inited) MPI_Init(nullptr, nullptr);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  is_root = rank == 0;
  std::unique_ptr<SweepRun> run;
  std::string error;
  try {
    run = std::make_unique<SweepRun>(spec, base, dir, rank == 0 ? resume : SweepRun::Resume::Worker);
    if (rank == 0 && !run->pending().empty()) (void)run->case_for(run->pending().front());
  } catch (const std::exception& e) {
    error = e.what();
  }
  // rank 0 decides what is pending (it read the folder); everyone gets the same list
  int n = 0;
  std::vector<int> pending;
  if (rank == 0 && error.empty()) pending = run->pending(), n = static_cast<int>(pending.size());
  if (rank == 0 && !error.empty()) n = -1;
  MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (n < 0) {
    MPI_Finalize();
    if (rank == 0) throw InputError("(command line)", 0, "sweep", error);
    return 2;
  }
  if (!error.empty()) throw Error("rank " + std::to_string(rank) + ": " + error);
  pending.resize(n);
  MPI_Bcast(pending.data(), n, MPI_INT, 0, MPI_COMM_WORLD);
  const int total = static_cast<int>(run->points().size());
  int done = total - n;
  if (rank == 0)
    std::printf("%d MPI ranks, %d points to compute (%d resumed)\n", size, n, run->resumed_count());
  auto compute = [&](int i) {
    SweepPointResult r;
    try {
      r = compute_sweep_point(run->case_for(i), spec);
    } catch (const std::exception& e) {
      r.status = "failed";
      r.message = e.what();
    }
    r.index = i;
    return r;
  };
  auto receive_one = [&](bool block) {
    int flag = 0;
    MPI_Status st;
    if (block)
      MPI_Probe(MPI_ANY_SOURCE, 1, MPI_COMM_WORLD, &st), flag = 1;
    else
      MPI_Iprobe(MPI_ANY_SOURCE, 1, MPI_COMM_WORLD, &flag, &st);
    if (!flag) return false;
    int len = 0;
    MPI_Get_count(&st, MPI_CHAR, &len);
    std::string text(static_cast<size_t>(len), '\0');
    MPI_Recv(text.data(), len, MPI_CHAR, st.MPI_SOURCE, 1, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    const SweepPointResult r = point_result_from_json(nlohmann::json::parse(text));
    run->record(r);
    report(*run, r, ++done, total);
    return true;
  };
  int mine_left_elsewhere = 0;
  for (int k = 0; k < n; ++k)
    if (k % size != 0) ++mine_left_elsewhere;
  for (int k = rank; k < n; k += size) {
    const SweepPointResult r = compute(pending[k]);
    if (rank == 0) {
      run->record(r);
      report(*run, r, ++done, total);
      while (mine_left_elsewhere > 0 && receive_one(false)) --mine_left_elsewhere;
    } else {
      const std::string text = point_result_json(r).dump();
      MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, 1, MPI_COMM_WORLD);
    }
  }
  if (rank == 0) {
    while (mine_left_elsewhere > 0 && receive_one(true)) --mine_left_elsewhere;
    if (n == 0) run->write();
  }
  MPI_Barrier(MPI_COMM_WORLD);
  MPI_Finalize();
  return 0;
}
#endif

// ---------------------------------------------------------------- plots

const render::RGB kColours[] = {{30, 80, 200},  {200, 40, 40},  {40, 150, 60}, {150, 60, 170},
                                {230, 130, 20}, {20, 160, 170}, {120, 90, 40}, {90, 90, 90}};

void plot_sweep(const SweepRun& run, const std::string& path) {
  const auto& cols = run.columns();
  const auto& pts = run.points();
  auto num = [](const std::string& s, double& x) {
    char* end = nullptr;
    x = std::strtod(s.c_str(), &end);
    return end == s.c_str() + s.size() && !s.empty();
  };
  // x: the first column; one line per combination of the other columns (first 8)
  std::map<std::string, size_t> line_of;
  std::vector<std::string> line_names;
  render::PlotPanel tov, fh;
  tov.title = "take-off velocity";
  tov.x_label = fh.x_label = cols[0];
  tov.y_label = "TOV (m/s)";
  fh.title = "take-off fly height";
  fh.y_label = "fly height (nm)";
  for (size_t k = 0; k < pts.size(); ++k) {
    const auto& r = run.results()[k];
    double x = 0.0;
    if (!num(pts[k][0], x)) return;  // a word-valued first field: no plot
    std::string key;
    for (size_t c = 1; c < cols.size(); ++c) key += (c > 1 ? " " : "") + cols[c] + "=" + pts[k][c];
    if (!line_of.count(key)) {
      if (line_of.size() >= 8) continue;
      line_of[key] = line_names.size();
      line_names.push_back(key);
      for (auto* p : {&tov, &fh}) {
        render::Series s;
        s.label = key;
        s.colour = kColours[line_names.size() - 1];
        s.markers = true;
        p->series.push_back(s);
      }
    }
    const size_t l = line_of[key];
    const bool ok = r.status == "ok";
    const double nan = std::nan("");
    tov.series[l].x.push_back(x);
    tov.series[l].y.push_back(ok ? r.take_off_velocity_m_s : nan);
    fh.series[l].x.push_back(x);
    fh.series[l].y.push_back(ok ? r.take_off_fly_height_m * 1e9 : nan);
  }
  // lines drawn in x order (zipped sweeps may list values in any order)
  for (auto* p : {&tov, &fh})
    for (auto& s : p->series) {
      std::vector<size_t> ord(s.x.size());
      for (size_t k = 0; k < ord.size(); ++k) ord[k] = k;
      std::sort(ord.begin(), ord.end(), [&](size_t a, size_t b) { return s.x[a] < s.x[b]; });
      std::vector<double> x, y;
      for (size_t k : ord) x.push_back(s.x[k]), y.push_back(s.y[k]);
      s.x = x, s.y = y;
    }
  render::PlotOptions po;
  po.width = 720;
  po.panel_height = 260;
  po.caption = "liftoff sweep: " + run.spec().axes[0].name + (cols.size() > 1 ? " (lines: other fields)" : "");
  render::write_plot_png(path, {tov, fh}, po);
}

void plot_histograms(const SweepRun& run, const std::string& path) {
  std::vector<double> tov, fh;
  for (const auto& r : run.results())
    if (r.status == "ok") tov.push_back(r.take_off_velocity_m_s), fh.push_back(r.take_off_fly_height_m * 1e9);
  if (tov.size() < 2) return;
  auto hist = [](const std::vector<double>& v, const std::string& title, const std::string& xl) {
    const double lo = *std::min_element(v.begin(), v.end()), hi = *std::max_element(v.begin(), v.end());
    const int bins = std::max(5, std::min(30, static_cast<int>(std::sqrt(static_cast<double>(v.size()))) + 1));
    const double w = hi > lo ? (hi - lo) / bins : 1.0;
    render::Series s;
    s.bars = true;
    s.label = std::to_string(v.size()) + " samples";
    for (int b = 0; b < bins; ++b) s.x.push_back(lo + (b + 0.5) * w), s.y.push_back(0.0);
    for (double x : v) s.y[std::min(bins - 1, static_cast<int>((x - lo) / w))] += 1.0;
    const SampleStats st = sample_stats(v);
    render::PlotPanel p;
    p.title = title;
    p.x_label = xl;
    p.y_label = "count";
    p.series.push_back(s);
    p.markers.push_back({st.p5, "p5", {150, 150, 150}});
    p.markers.push_back({st.p50, "median", {200, 40, 40}});
    p.markers.push_back({st.p95, "p95", {150, 150, 150}});
    p.y_lo = 0.0;
    p.y_hi = *std::max_element(s.y.begin(), s.y.end()) * 1.15;
    return p;
  };
  render::PlotOptions po;
  po.width = 720;
  po.panel_height = 260;
  po.caption = "liftoff sweep --monte-carlo: " + std::to_string(run.points().size()) + " samples, seed " +
               std::to_string(run.spec().seed);
  render::write_plot_png(path, {hist(tov, "take-off velocity", "TOV (m/s)"),
                                hist(fh, "take-off fly height", "fly height (nm)")}, po);
}

/// Overlaid start-up histories (the paper's Figs 8, 11, ...): trailing-edge fly height and pitch
/// change from rest against time for two points: those whose first field has the --history
/// values, else the first and the last point.
std::vector<int> history_points(const SweepRun& run, const std::vector<std::string>& values) {
  if (values.empty()) return {0, static_cast<int>(run.points().size()) - 1};
  std::vector<int> chosen;
  for (const std::string& v : values) {
    int found = -1;
    for (size_t k = 0; k < run.points().size() && found < 0; ++k)
      if (run.points()[k][0] == v || std::strtod(run.points()[k][0].c_str(), nullptr) == std::strtod(v.c_str(), nullptr))
        found = static_cast<int>(k);
    if (found < 0) throw InputError("(command line)", 0, "--history", "no point has " + run.columns()[0] + " = " + v);
    chosen.push_back(found);
  }
  return chosen;
}

void plot_startup(const SweepRun& run, const std::vector<std::string>& values, const std::string& path) {
  const std::vector<int> chosen = history_points(run, values);
  render::PlotPanel fh, pitch;
  fh.title = "start-up: trailing-edge fly height";
  fh.x_label = pitch.x_label = "time (ms)";
  fh.y_label = "TE fly height (nm)";
  pitch.title = "start-up: pitch change from rest";
  pitch.y_label = "pitch change (urad)";
  size_t colour = 0;
  for (int i : chosen) {
    const auto& h = run.results()[i].history;
    if (h.is_null() || !h.contains("time_ms")) continue;
    render::Series a, b;
    a.label = b.label = describe(run, i);
    a.colour = b.colour = kColours[colour++ % 8];
    a.x = b.x = h["time_ms"].get<std::vector<double>>();
    a.y = h["te_fly_height_nm"].get<std::vector<double>>();
    b.y = h["pitch_change_urad"].get<std::vector<double>>();
    fh.series.push_back(a);
    pitch.series.push_back(b);
  }
  if (fh.series.empty()) return;
  render::PlotOptions po;
  po.width = 720;
  po.panel_height = 260;
  po.caption = "liftoff sweep --dynamic: start-up histories";
  render::write_plot_png(path, {fh, pitch}, po);
}

void summarise(const SweepRun& run) {
  int ok = 0, failed = 0, nto = 0;
  for (const auto& r : run.results()) ok += r.status == "ok", failed += r.status == "failed", nto += r.status == "no-take-off";
  std::printf("%zu points: %d ok, %d no take-off, %d failed (%d resumed from an earlier run)\n",
              run.results().size(), ok, nto, failed, run.resumed_count());
  if (run.spec().monte_carlo_samples > 0 && ok > 1) {
    const nlohmann::json st = sweep_statistics(run);
    const auto& t = st["take_off_velocity_m_s"];
    const auto& h = st["take_off_fly_height_nm"];
    std::printf("TOV mean %.4f std %.4f m/s (p5 %.4f, p50 %.4f, p95 %.4f)\n", t["mean"].get<double>(),
                t["std"].get<double>(), t["p5"].get<double>(), t["p50"].get<double>(), t["p95"].get<double>());
    std::printf("take-off fly height mean %.3f std %.3f nm (p5 %.3f, p50 %.3f, p95 %.3f)\n",
                h["mean"].get<double>(), h["std"].get<double>(), h["p5"].get<double>(), h["p50"].get<double>(),
                h["p95"].get<double>());
    for (auto it = st["sensitivity"].begin(); it != st["sensitivity"].end(); ++it)
      std::printf("  dTOV/d%s = %.5g m/s per unit (correlation %.3f)\n", it.key().c_str(),
                  it.value()["tov_slope_m_s_per_unit"].get<double>(), it.value()["tov_correlation"].get<double>());
  }
}

}  // namespace

Command add_sweep(CLI::App& app) {
  auto opt = std::make_shared<SweepOptions>();
  CLI::App* sub = app.add_subcommand("sweep", "parameter sweeps and Monte Carlo tolerance studies of the TOV");
  sub->add_option("case", opt->input, "TOML case or CML run.dat")->required();
  sub->add_option("--set", opt->set,
                  "NAME=lo:hi:step or NAME=v1,v2,...: a swept field (dotted TOML key, or crown_nm, camber_nm, "
                  "twist_nm, taper_angle_rad, sigma_nm, friction_coefficient); repeat for a grid")
      ->allow_extra_args(false);  // one value per --set: the case may follow
  sub->add_flag("--zip", opt->zip, "advance the --set lists together instead of a full grid");
  sub->add_option("--monte-carlo", opt->monte_carlo, "Monte Carlo study with N samples of the --vary fields");
  sub->add_option("--vary", opt->vary, "NAME=normal(mean,std) or NAME=uniform(lo,hi); repeatable")
      ->allow_extra_args(false);
  sub->add_option("--seed", opt->seed, "Monte Carlo seed (1)");
  sub->add_option("-o,--output", opt->output_dir, "output folder (default: the case's outputs.directory/sweep)");
  sub->add_option("--jobs,-j", opt->jobs, "points computed at once in worker processes (1: in this process)");
  sub->add_flag("--resume", opt->resume, "continue the sweep in DIR (it must exist; the default resumes when it does)");
  sub->add_flag("--fresh", opt->fresh, "discard the results already in DIR and start over");
  sub->add_flag("--mpi", opt->mpi, "distribute the points over MPI ranks (implied under mpirun with > 1 rank)");
  sub->add_flag("--dynamic", opt->dynamic,
                "each point a take-off run (solver/takeoff.hpp; the case's dynamics.mode, hybrid by default) "
                "instead of the quasi-static TOV");
  sub->add_option("--startup-ms", opt->startup_ms, "--dynamic: length of the dynamic start-up, ms "
                                                   "(dynamics.startup_duration_s; default: the case's)");
  sub->add_option("--history", opt->history, "--dynamic: the two values of the first field whose start-up "
                                             "histories DIR/startup.png overlays (default: first and last point)")
      ->delimiter(',');
  sub->add_flag("--no-plots", opt->no_plots, "write no PNG plots");
  sub->add_option("--criterion", opt->criterion, "take-off when contact force / preload falls to this (0.01)");
  sub->add_option("--steps", opt->steps, "speed steps of each quasi-static TOV (12)");
  sub->add_option("--max-speed", opt->max_speed, "largest speed of each TOV search, m/s (default: the case's rpm)");
  sub->add_option("--nx", opt->nx, "grid nodes along x (uniform grid)");
  sub->add_option("--ny", opt->ny, "grid nodes along y");
  Runner run = [opt]() -> int {
    const SweepOptions& o = *opt;
    const bool use_mpi = mpi_requested(o);
#if !LIFTOFF_HAVE_MPI
    if (use_mpi)
      throw InputError("(command line)", 0, "--mpi",
                       "this liftoff was built without MPI: install Open MPI (libopenmpi-dev) and reconfigure "
                       "with -DLIFTOFF_ENABLE_MPI=ON, or run without mpirun and use --jobs N on one machine");
#endif
    if (o.jobs < 1) throw InputError("(command line)", 0, "--jobs", "must be at least 1, got " + std::to_string(o.jobs));
    if (o.resume && o.fresh) throw InputError("(command line)", 0, "--resume", "--resume and --fresh exclude each other");
    if (!(o.criterion > 0.0 && o.criterion < 1.0))
      throw InputError("(command line)", 0, "--criterion", "must lie in (0, 1), got " + std::to_string(o.criterion));
    if (o.steps < 2) throw InputError("(command line)", 0, "--steps", "must be at least 2");
    Case base = load_case(o.input);
    override_grid(base, o.nx, o.ny);
    note_grid_not_adapted(base, "sweep");
    if (o.startup_ms < 0.0)
      throw InputError("(command line)", 0, "--startup-ms", "must be > 0, got " + std::to_string(o.startup_ms));
    if (o.startup_ms > 0.0) base.dynamics.startup_duration_s = o.startup_ms * 1e-3;
    if ((o.startup_ms > 0.0 || !o.history.empty()) && !o.dynamic)
      throw InputError("(command line)", 0, o.startup_ms > 0.0 ? "--startup-ms" : "--history", "needs --dynamic");
    SweepSpec spec;
    for (const auto& s : o.set) spec.axes.push_back(parse_set_spec(s));
    for (const auto& v : o.vary) spec.vary.push_back(parse_vary_spec(v));
    spec.zip = o.zip;
    spec.monte_carlo_samples = o.monte_carlo;
    spec.seed = o.seed;
    spec.dynamic = o.dynamic;
    spec.criterion = o.criterion;
    spec.steps = o.steps;
    spec.max_speed_m_s = o.max_speed;
    const std::string dir = o.output_dir.empty() ? base.outputs.directory + "/sweep" : o.output_dir;
    const SweepRun::Resume resume =
        o.fresh ? SweepRun::Resume::Fresh : o.resume ? SweepRun::Resume::Require : SweepRun::Resume::Auto;
    std::unique_ptr<SweepRun> run;
#if LIFTOFF_HAVE_MPI
    if (use_mpi) {
      bool is_root = false;
      const int rc = run_with_mpi(spec, base, dir, resume, is_root);
      if (!is_root || rc != 0) return rc;
      // rank 0: reread the finished table for the plots and the summary
      run = std::make_unique<SweepRun>(spec, base, dir, SweepRun::Resume::Require);
    }
#endif
    if (!run) {
      run = std::make_unique<SweepRun>(spec, base, dir, resume);
      const std::vector<int> pending = run->pending();
      std::printf("%zu points (%d already done in %s), %s TOV\n", run->points().size(), run->resumed_count(),
                  dir.c_str(), spec.dynamic ? "hybrid dynamic" : "quasi-static");
      std::fflush(stdout);
      // a bad --set value or path is an input error now, not a failed point per value
      if (!pending.empty()) (void)run->case_for(pending.front());
      if (spec.dynamic) (void)history_points(*run, o.history);
      if (pending.empty()) {
        run->write();
      } else if (o.jobs == 1) {
        int done = run->resumed_count();
        const int total = static_cast<int>(run->points().size());
        SweepRun& rr = *run;
        for (int i : pending) {
          SweepPointResult r;
          try {
            r = compute_sweep_point(rr.case_for(i), spec);
          } catch (const std::exception& e) {
            r.status = "failed";
            r.message = e.what();
          }
          r.index = i;
          rr.record(r);
          report(rr, r, ++done, total);
        }
      } else {
        run_with_workers(*run, o, std::min<int>(o.jobs, static_cast<int>(pending.size())));
      }
    }
    if (!o.no_plots) {
      if (spec.monte_carlo_samples > 0) {
        plot_histograms(*run, dir + "/monte_carlo.png");
      } else {
        plot_sweep(*run, dir + "/sweep.png");
      }
      if (spec.dynamic) plot_startup(*run, o.history, dir + "/startup.png");
    }
    summarise(*run);
    std::printf("wrote %s, %s\n", run->csv_path().c_str(), run->json_path().c_str());
    return 0;
  };
  return {sub, run};
}

Command add_sweep_point(CLI::App& app) {
  auto opt = std::make_shared<PointOptions>();
  CLI::App* sub = app.add_subcommand("sweep-point", "one point of a sweep (used by sweep --jobs)");
  sub->group("");  // hidden
  sub->add_option("case", opt->case_file, "the point's case (TOML)");
  sub->add_option("result", opt->result_file, "where to write the result JSON");
  sub->add_flag("--serve", opt->serve,
                "serve points: read 'CASE<TAB>RESULT' lines on stdin, answer 'done' on fd 3");
  sub->add_flag("--dynamic", opt->dynamic, "hybrid dynamic take-off");
  sub->add_option("--criterion", opt->criterion, "");
  sub->add_option("--steps", opt->steps, "");
  sub->add_option("--max-speed", opt->max_speed, "");
  Runner run = [opt]() -> int {
    SweepSpec spec;
    spec.dynamic = opt->dynamic;
    spec.criterion = opt->criterion;
    spec.steps = opt->steps;
    spec.max_speed_m_s = opt->max_speed;
    auto one = [&](const std::string& case_file, const std::string& result_file) {
      SweepPointResult r;
      try {
        r = compute_sweep_point(read_case_toml(case_file), spec);
      } catch (const std::exception& e) {
        r.status = "failed";
        r.message = e.what();
      }
      write_file_atomic(result_file, point_result_json(r).dump() + "\n");
    };
    if (!opt->serve) {
      if (opt->case_file.empty() || opt->result_file.empty())
        throw InputError("", 0, "sweep-point", "needs CASE and RESULT (or --serve)");
      one(opt->case_file, opt->result_file);
      return 0;
    }
    std::string line;
    while (std::getline(std::cin, line)) {
      const size_t tab = line.find('\t');
      if (tab == std::string::npos) continue;
      one(line.substr(0, tab), line.substr(tab + 1));
      std::fflush(stdout);
      static const char kDone[] = "done\n";
      if (write(3, kDone, sizeof kDone - 1) != static_cast<ssize_t>(sizeof kDone - 1)) return 1;
    }
    return 0;
  };
  return {sub, run};
}

}  // namespace liftoff::app
