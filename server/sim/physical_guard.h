// The plausibility guard of the simulated world: MuJoCo can integrate states no NAO reaches
// (a huge push flinging the robot across the room, a contact blow-up) without a warning or a
// non-finite number. Such a state is treated as divergence (sim_diverged + reset, trials report
// `diverged: true`). The bounds are generous for a 5.3 kg, 0.57 m robot (docs/api.md *Physical
// limits*): its CoM falls at about sqrt(2 g h) ≈ 2.3 m/s from standing and its joints turn at
// well under 10 rad/s.
#pragma once

#include <string>

#include "server/sim/mujoco_world.h"

namespace safefall {

struct PhysicalBounds {
  double arena_half_width_m = 12.0;  // |x|, |y| of the robot CoM (objects live in ±10 m)
  double min_com_height_m = -0.5;    // below the floor
  double max_com_height_m = 2.0;     // thrown into the air
  double max_com_speed_m_s = 20.0;
  double max_dof_speed = 200.0;  // any robot joint or root DoF, rad/s (m/s for translations)
};

// Empty if the world's robot state is plausible, else why not (for the sim_diverged event).
std::string NonPhysicalReason(const MujocoWorld& world, const PhysicalBounds& bounds = {});

}  // namespace safefall
