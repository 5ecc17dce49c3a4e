#include "sweep_runner.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <map>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "asv/core/interrupt.h"
#include "asv/core/io.h"

namespace asv::app {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

std::optional<nlohmann::json> ReadReport(const fs::path& run_dir) {
  auto text = ReadFile(run_dir / "report.json", std::uintmax_t{64} << 20);
  if (!text.ok()) return std::nullopt;
  auto j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("status") || !j["status"].is_string()) return std::nullopt;
  return j;
}

bool MissionSucceeded(const fs::path& run_dir) {
  auto j = ReadReport(run_dir);
  return j && j->value("success", false);
}

// An existing campaign.json must list the same run ids.
Status CheckCampaignFile(const Campaign& c, const fs::path& dir) {
  const fs::path file = dir / "campaign.json";
  std::error_code ec;
  if (!fs::exists(file, ec)) return Status::Ok();
  auto text = ReadFile(file, std::uintmax_t{256} << 20);
  if (!text.ok()) return text.status();
  auto j = nlohmann::json::parse(*text, nullptr, false);
  std::vector<std::string> ids;
  if (!j.is_discarded() && j.is_object() && j.contains("runs") && j["runs"].is_array()) {
    for (const auto& r : j["runs"]) ids.push_back(r.is_object() ? r.value("id", "") : "");
  }
  std::vector<std::string> ours;
  for (const CampaignRun& r : c.runs) ours.push_back(r.id);
  if (ids != ours) {
    return Status::InvalidInput(fmt::format(
        "--out {}: its campaign.json lists another campaign ({} runs, this one has {}); use another folder",
        dir.string(), ids.size(), ours.size()));
  }
  return Status::Ok();
}

void RemoveStaleStaging(const fs::path& dir, const std::string& id) {
  const std::string prefix = "." + id + ".tmp-";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.compare(0, prefix.size(), prefix) == 0) fs::remove_all(e.path(), ec);
  }
}

std::string Duration(double s) {
  const long t = std::lround(s);
  if (t >= 3600) return fmt::format("{}h{:02d}m", t / 3600, (t % 3600) / 60);
  if (t >= 60) return fmt::format("{}m{:02d}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

// A started child: fork + exec with stdout / stderr to the log, stdin from /dev/null.
pid_t Spawn(const std::string& program, const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(program.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::string log_path = log.string();
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid != 0) return pid;  // parent (or -1)
  // Child: only async-signal-safe calls until exec. SIGTERM when the sweep
  // dies (killed, SIGPIPE): the run reports "interrupted" instead of going on
  // as an orphan that a rerun would race.
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) _exit(125);
  const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int in = open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (fd < 0 || in < 0) _exit(126);
  dup2(in, 0);
  dup2(fd, 1);
  dup2(fd, 2);
  execv(program.c_str(), argv.data());
  static const char kMsg[] = "asv sweep: exec of the asv program failed\n";
  (void)!write(2, kMsg, sizeof(kMsg) - 1);
  _exit(127);
}

struct Running {
  std::size_t run;  // index into the campaign's runs
  Clock::time_point start;
};

class ShardRun {
 public:
  ShardRun(const Campaign& c, const SweepOptions& o) : c_(c), o_(o) {}

  Result<SweepOutcome> Run(const std::vector<std::size_t>& mine);

 private:
  void Finished(pid_t pid, int status);
  void Progress(const CampaignRun& r, const std::string& what, double wall_s);

  const Campaign& c_;
  const SweepOptions& o_;
  SweepOutcome out_;
  std::map<pid_t, Running> running_;
  std::size_t pending_ = 0;  // not started yet
  double run_wall_sum_s_ = 0.0;
  int runs_timed_ = 0;
};

void ShardRun::Progress(const CampaignRun& r, const std::string& what, double wall_s) {
  if (o_.progress == nullptr) return;
  const int done = out_.skipped + out_.completed + out_.errors;
  const std::size_t left = pending_ + running_.size();
  std::string eta = "time left unknown";
  if (runs_timed_ > 0) {
    const double per_run = run_wall_sum_s_ / runs_timed_;
    const double slots = static_cast<double>(std::max<std::size_t>(1, std::min<std::size_t>(o_.jobs, left)));
    eta = "about " + Duration(per_run * static_cast<double>(left) / slots) + " left";
  }
  if (left == 0) eta = "shard done";
  std::fprintf(o_.progress, "asv sweep: shard %d/%d: %d/%d runs done (%d skipped), %d mission(s) failed, %d error(s), %s; %s %s (%.1f s)\n",
               o_.shard.index, o_.shard.count, done, out_.total, out_.skipped, out_.mission_failures, out_.errors,
               eta.c_str(), r.id.c_str(), what.c_str(), wall_s);
  std::fflush(o_.progress);
}

void ShardRun::Finished(pid_t pid, int status) {
  const auto it = running_.find(pid);
  if (it == running_.end()) return;
  const CampaignRun& r = c_.runs[it->second.run];
  const double wall_s = std::chrono::duration<double>(Clock::now() - it->second.start).count();
  running_.erase(it);
  run_wall_sum_s_ += wall_s;
  ++runs_timed_;
  const fs::path dir = o_.out_dir / r.id;
  std::string what;
  if (RunIsComplete(dir)) {
    ++out_.completed;
    const bool ok = MissionSucceeded(dir);
    if (!ok) ++out_.mission_failures;
    what = ok ? "succeeded" : "mission failed";
  } else {
    ++out_.errors;
    what = WIFEXITED(status) ? fmt::format("left no complete report (exit {}; see logs/{}.log)", WEXITSTATUS(status), r.id)
                             : fmt::format("left no complete report (signal {}; see logs/{}.log)",
                                           WIFSIGNALED(status) ? WTERMSIG(status) : 0, r.id);
  }
  Progress(r, what, wall_s);
}

Result<SweepOutcome> ShardRun::Run(const std::vector<std::size_t>& mine) {
  out_.total = static_cast<int>(mine.size());
  std::vector<std::size_t> todo;
  for (std::size_t i : mine) {
    const fs::path dir = o_.out_dir / c_.runs[i].id;
    if (RunIsComplete(dir)) {
      ++out_.skipped;
      if (!MissionSucceeded(dir)) ++out_.mission_failures;
    } else {
      todo.push_back(i);
    }
  }
  pending_ = todo.size();
  if (o_.progress != nullptr) {
    std::fprintf(o_.progress, "asv sweep: shard %d/%d (%s): %d of the campaign's %zu runs, %d complete already, %zu to run, %d at a time\n",
                 o_.shard.index, o_.shard.count, o_.shard.source.c_str(), out_.total, c_.runs.size(), out_.skipped,
                 todo.size(), o_.jobs);
    std::fflush(o_.progress);
  }
  std::size_t next = 0;
  bool stopping = false;
  while (next < todo.size() || !running_.empty()) {
    if (!stopping && InterruptRequested()) {
      stopping = true;
      out_.interrupted = true;
      for (const auto& [pid, r] : running_) kill(pid, SIGTERM);
    }
    while (!stopping && next < todo.size() && static_cast<int>(running_.size()) < o_.jobs) {
      const CampaignRun& r = c_.runs[todo[next]];
      const fs::path dir = o_.out_dir / r.id;
      RemoveStaleStaging(o_.out_dir, r.id);
      std::error_code ec;
      const bool stale = fs::exists(dir, ec);
      const pid_t pid = Spawn(o_.program, RunArguments(r, c_.options, dir, stale), o_.out_dir / "logs" / (r.id + ".log"));
      if (pid < 0) return Status::IoError("asv sweep: fork failed");
      running_[pid] = Running{todo[next], Clock::now()};
      ++next;
      --pending_;
    }
    if (stopping && next < todo.size()) {
      pending_ = 0;
      next = todo.size();  // never started: left for the rerun
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid > 0) {
      Finished(pid, status);
    } else if (pid < 0 && running_.empty()) {
      break;
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  return out_;
}

}  // namespace

bool RunIsComplete(const fs::path& run_dir) {
  auto j = ReadReport(run_dir);
  return j && (*j)["status"].get<std::string>() != "interrupted";
}

Result<SweepOutcome> RunSweep(const Campaign& campaign, const SweepOptions& options) {
  if (options.jobs < 1) return Status::InvalidInput("--jobs must be at least 1");
  std::error_code ec;
  if (fs::exists(options.out_dir, ec) && !fs::is_directory(options.out_dir, ec)) {
    return Status::InvalidInput("--out " + options.out_dir.string() + ": exists and is not a folder");
  }
  ASV_RETURN_IF_ERROR(CheckCampaignFile(campaign, options.out_dir));
  fs::create_directories(options.out_dir / "logs", ec);
  if (ec) return Status::IoError("cannot create " + (options.out_dir / "logs").string() + ": " + ec.message());
  if (!fs::exists(options.out_dir / "campaign.json", ec)) {
    ASV_RETURN_IF_ERROR(WriteFileAtomic(options.out_dir / "campaign.json", CampaignJson(campaign)));
  }
  const auto shards = AssignShards(campaign.runs, options.shard.count);
  ShardRun run(campaign, options);
  return run.Run(shards[static_cast<std::size_t>(options.shard.index)]);
}

}  // namespace asv::app
