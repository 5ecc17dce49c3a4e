// User commands (the paper's User module, US): one command per line,
//   <sim-time-s> <command> [args]     in a script (--commands FILE)
//   <command> [args]                  interactively (--interactive, stdin)
// Commands (world frame, metres; yaw and yaw rate in degrees, as on the command
// line everywhere):
//   takeoff | land | hover | home
//   goto x y z yaw | inspect x y z yaw
//   vinspect cx cy cz nx ny nz width height     (surface centre, normal, size)
//   pinspect x0 y0 z0 x1 y1 z1                  (line on the surface)
//   suspend | resume | abort
//   teleop on | teleop off | teleop vel vx vy vz yaw_rate_deg_s
//   speed vmin vmax                             (m/s, 0 < vmin <= vmax)
// Blank lines and lines starting with '#' are ignored.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "asv/core/status.h"
#include "asv/core/time.h"

namespace asv::executive {

enum class CommandKind {
  kTakeOff,
  kLand,
  kHover,
  kHome,
  kGoTo,
  kInspect,
  kVisualInspect,
  kPhysicalInspect,
  kSuspend,
  kResume,
  kAbort,
  kTeleopOn,
  kTeleopOff,
  kTeleopVel,
  kSpeed,
};

struct UserCommand {
  CommandKind kind = CommandKind::kHover;
  SimTimeNs t = 0;              // when it takes effect (scripts); arrival time (stdin)
  std::vector<double> values;   // arguments, as written (degrees stay degrees)
  std::string text;             // the command as written, for logs
  int line = 0;                 // line in the script, 0 for stdin
};

// Parses one command without a time stamp ("goto 1 2 0.5 90"). The message
// says what is wrong and shows the expected form.
Result<UserCommand> ParseCommand(std::string_view text);

// Parses a script; errors name `name` (the file) and the line. Times must be
// finite, >= 0 and non-decreasing.
Result<std::vector<UserCommand>> ParseCommandScript(std::string_view text, const std::string& name);
Result<std::vector<UserCommand>> LoadCommandScript(const std::string& path);

}  // namespace asv::executive
