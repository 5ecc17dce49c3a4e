#include "closed_loop_console.h"

#include <deque>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <variant>

#include <fmt/format.h>

#include "asv/executive/task_planner.h"
#include "asv/executive/user_module.h"
#include "closed_loop_report.h"

namespace asv::app {

namespace {

std::string Field(const executive::Event& e, const std::string& key) {
  const executive::EventValue* v = e.Find(key);
  return v != nullptr && std::holds_alternative<std::string>(*v) ? std::get<std::string>(*v) : std::string();
}

std::string Trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

// What the task planner does after the cycle that took the commands.
std::string PlannerState(const executive::EventLog& log, std::size_t from, const executive::TaskPlanner& tp,
                         const executive::Beliefs& b) {
  for (std::size_t i = from; i < log.events().size(); ++i) {
    const executive::Event& e = log.events()[i];
    if (e.type == "macro_start") return fmt::format("started {} ({})", Field(e, "action"), Field(e, "goal"));
  }
  if (tp.teleop()) return "manual control (teleop)";
  if (tp.suspended()) return "suspended (resume to go on)";
  if (tp.Idle()) return "idle (no goal)";
  std::string plan;
  for (const std::string& s : tp.PreviewPlan(b)) plan += (plan.empty() ? "" : " > ") + s;
  return plan.empty() ? "busy" : "plan: " + plan;
}

}  // namespace

EventStream::~EventStream() {
  if (f_ != nullptr) std::fclose(f_);
}

Status EventStream::Open(const std::filesystem::path& file) {
  f_ = std::fopen(file.c_str(), "wb");
  if (f_ == nullptr) return Status::IoError("cannot create " + file.string());
  written_ = 0;
  return Status::Ok();
}

void EventStream::Append(const executive::EventLog& log) {
  if (f_ == nullptr) return;
  for (; written_ < log.events().size(); ++written_) {
    const std::string line = EventJsonLine(log.events()[written_]) + "\n";
    std::fwrite(line.data(), 1, line.size(), f_);
    std::fflush(f_);
  }
}

const char* ConsoleHelp() {
  return "commands (world frame, metres, degrees):\n"
         "  takeoff | land | hover | home\n"
         "  goto x y z yaw | inspect x y z yaw\n"
         "  vinspect cx cy cz nx ny nz width height   (surface centre, normal, size)\n"
         "  pinspect x0 y0 z0 x1 y1 z1                (line on the surface)\n"
         "  suspend | resume | abort\n"
         "  teleop on | teleop off | teleop vel vx vy vz yaw_rate_deg_s\n"
         "  speed vmin vmax                           (m/s)\n"
         "  help                                      this list\n"
         "  quit                                      end the run (so does the end of input)\n";
}

struct RunConsole::Shared {
  std::mutex mu;
  std::deque<std::string> lines;  // typed, not yet delivered
  bool ended = false, quit = false;
};

void RunConsole::Start() {
  shared_ = std::make_shared<Shared>();
  std::thread([sh = shared_] {
    std::string line;
    bool quit = false;
    while (!quit && std::getline(std::cin, line)) {
      const std::string cmd = Trimmed(line);
      if (cmd == "help") {
        std::fputs(ConsoleHelp(), stdout);
        std::fflush(stdout);
      } else if (cmd == "quit") {
        quit = true;
      } else if (!cmd.empty()) {
        std::lock_guard<std::mutex> lock(sh->mu);
        sh->lines.push_back(cmd);
      }
    }
    std::lock_guard<std::mutex> lock(sh->mu);
    sh->ended = true;
    sh->quit = quit;
  }).detach();
}

bool RunConsole::Deliver(executive::UserModule* us) {
  if (!shared_) return false;
  std::lock_guard<std::mutex> lock(shared_->mu);
  for (std::string& l : shared_->lines) us->Push(std::move(l));
  shared_->lines.clear();
  return shared_->ended;
}

std::string RunConsole::end_reason() const {
  if (!shared_) return {};
  std::lock_guard<std::mutex> lock(shared_->mu);
  return shared_->quit ? "quit" : "end of input";
}

void RunConsole::Answer(const executive::EventLog& log, std::size_t from, const executive::TaskPlanner& tp,
                        const executive::Beliefs& b) const {
  for (std::size_t i = from; i < log.events().size(); ++i) {
    const executive::Event& e = log.events()[i];
    if (e.type != "user_command" && e.type != "user_command_rejected") continue;
    const bool ok = e.type == "user_command";
    std::printf("[%7.2f s] %s: %s; task planner: %s\n", NsToSeconds(e.t), Field(e, "command").c_str(),
                ok ? "accepted" : ("rejected: " + Field(e, "reason")).c_str(), PlannerState(log, from, tp, b).c_str());
  }
  std::fflush(stdout);
}

}  // namespace asv::app
