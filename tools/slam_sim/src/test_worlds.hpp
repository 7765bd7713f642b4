#pragma once
// Small scenarios the tests generate in a temp folder (fast: a few seconds at most).
#include <string>

namespace slam::sim::test_worlds {

/// A 6 x 4 m room with a box, a cylinder and a shallow ramp; the robot drives
/// a short loop. `extra` is appended (later sections override nothing: use
/// it for sections the base does not have).
inline std::string room(const std::string& motion = "", const std::string& sensors = "") {
  return std::string(R"(
[world]
name = tiny_room
seed = 11
dataset = 7
start_time = 1500000000.0
wall_height = 2.0
[walls]
outer = rectangle 0 0 6 4
[obstacles]
crate = box 4.8 3.2 0.5 0.4 10 height=0.7 color=150,90,40
bin = cylinder 0.7 3.3 0.2 height=0.5
[ramps]
hump = ramp 3.0 0.9 1.6 1.2 0 0.06 flat=0.4
[floor]
resolution = 0.01
)") + (motion.empty() ? R"(
[motion]
waypoints = 1.0 1.0  5.0 1.0  5.0 2.6  1.0 2.6
laps = 1
start_pause = 0.5
end_pause = 0.5
)"
                        : motion) +
         (sensors.empty() ? R"(
[kinect]
rate = 2
start_delay = 0.6
max_frames = 3
)"
                          : sensors);
}

}  // namespace slam::sim::test_worlds
