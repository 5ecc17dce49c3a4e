// `asv traj --waypoints "x,y,z[,yaw_deg];..." [--max-speed V] [--max-acc A] [--rate HZ]`:
// the trajectory supervisor's quintic references (planning/quintic_trajectory.h)
// as CSV on stdout: t,x,y,z,vx,vy,vz,ax,ay,az,yaw,yaw_rate (SI units, yaw in
// radians as the references carry it). Exit 2 on a malformed waypoint list.
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "asv/core/pose.h"
#include "asv/planning/quintic_trajectory.h"
#include "command.h"

namespace asv::app {
namespace {

// The most reference samples one call prints (about 100 bytes of CSV each).
constexpr double kMaxSamples = 1e6;
// The largest waypoint coordinate, m.
constexpr double kMaxCoordinateM = 1e5;

// Parses "x,y,z[,yaw_deg];x,y,z[,yaw_deg];..."; yaws are all given or none.
Status ParseWaypoints(const std::string& text, std::vector<Eigen::Vector3d>* pts,
                      std::vector<double>* yaws) {
  std::stringstream ss(text);
  std::string item;
  int index = 0;
  while (std::getline(ss, item, ';')) {
    if (item.find_first_not_of(" \t") == std::string::npos) continue;
    std::vector<double> v;
    std::stringstream is(item);
    std::string num;
    while (std::getline(is, num, ',')) {
      try {
        size_t used = 0;
        v.push_back(std::stod(num, &used));
        if (num.find_first_not_of(" \t", used) != std::string::npos) throw std::invalid_argument(num);
      } catch (const std::exception&) {
        return Status::InvalidInput("--waypoints: waypoint " + std::to_string(index) + " (\"" + item +
                                    "\"): \"" + num + "\" is not a number");
      }
    }
    for (double x : v) {
      if (!std::isfinite(x) || std::abs(x) > kMaxCoordinateM) {
        return Status::InvalidInput("--waypoints: waypoint " + std::to_string(index) + " (\"" + item +
                                    "\"): coordinates and yaw must be finite and at most 1e5 in magnitude");
      }
    }
    if (v.size() != 3 && v.size() != 4)
      return Status::InvalidInput("--waypoints: waypoint " + std::to_string(index) + " (\"" + item +
                                  "\") needs x,y,z or x,y,z,yaw_deg");
    pts->emplace_back(v[0], v[1], v[2]);
    if (v.size() == 4) yaws->push_back(DegToRad(v[3]));
    ++index;
  }
  if (!yaws->empty() && yaws->size() != pts->size())
    return Status::InvalidInput("--waypoints: give a yaw for every waypoint or for none");
  if (pts->size() < 2) return Status::InvalidInput("--waypoints: need at least 2 waypoints");
  return Status::Ok();
}

}  // namespace

void AddTrajCommand(CLI::App& root, CommandTable& table) {
  CLI::App* sub = root.add_subcommand("traj", "Quintic trajectory references through waypoints (CSV)");
  auto waypoints = std::make_shared<std::string>();
  auto opt = std::make_shared<planning::TrajectoryOptions>();
  sub->add_option("--waypoints", *waypoints, "\"x,y,z[,yaw_deg];x,y,z[,yaw_deg];...\" (metres, degrees)")
      ->required();
  sub->add_option("--max-speed", opt->max_speed_mps, "speed limit of every segment, m/s (0.001 to 100)")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 100.0));
  sub->add_option("--max-acc", opt->max_acc_mps2, "acceleration limit, m/s^2 (0.001 to 1000)")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 1000.0));
  sub->add_option("--max-yaw-rate", opt->max_yaw_rate, "yaw rate limit, rad/s (0.001 to 100)")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 100.0));
  sub->add_option("--rate", opt->sample_rate_hz, "reference rate, Hz (0.01 to 10000; at most 1e6 samples)")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 10000.0));
  table.Add(sub, [waypoints, opt] {
    std::vector<Eigen::Vector3d> pts;
    std::vector<double> yaws;
    Status st = ParseWaypoints(*waypoints, &pts, &yaws);
    if (!st.ok()) return ReportStatus("traj", st);
    auto tr = planning::QuinticTrajectory::Build(pts, yaws, {}, *opt);
    if (!tr.ok()) return ReportStatus("traj", tr.status());
    const double samples = tr->Duration() * opt->sample_rate_hz + 1;
    if (!(samples <= kMaxSamples)) {
      return ReportStatus("traj", Status::InvalidInput(fmt::format(
                                      "--waypoints / --rate: the trajectory lasts {:.0f} s, {:.0f} samples at {} Hz; "
                                      "at most {:.0f} (lower --rate or shorten the path)",
                                      tr->Duration(), samples, opt->sample_rate_hz, kMaxSamples)));
    }
    std::string out = "t,x,y,z,vx,vy,vz,ax,ay,az,yaw,yaw_rate\n";
    char line[320];
    for (const auto& s : tr->SampleAtRate(opt->sample_rate_hz)) {
      const Reference& r = s.ref;
      std::snprintf(line, sizeof(line), "%.4f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", s.t_s,
                    r.p_W.x(), r.p_W.y(), r.p_W.z(), r.v_W.x(), r.v_W.y(), r.v_W.z(), r.a_W.x(), r.a_W.y(),
                    r.a_W.z(), r.yaw_rad, r.yaw_rate);
      out += line;
    }
    std::fwrite(out.data(), 1, out.size(), stdout);
    return 0;
  });
}

}  // namespace asv::app
