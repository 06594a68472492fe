#pragma once
// The collision checker of a Scene: its arena shrunk by the arena margin and
// its obstacles inflated by the scene's inflation (the drone becomes a point
// that must keep the margin from the arena's faces as from the obstacles).
#include "tubewatch/geometry/collision_checker.hpp"
#include "tubewatch/scene/scene.hpp"

namespace tubewatch {

/// CollisionChecker over scene.planning_arena() (the arena shrunk by
/// scene.effective_arena_margin(), default the inflation) and every obstacle
/// inflated by scene.inflation. A moving obstacle is taken at its position at
/// t = 0 (its `box`); the mission plans around its swept box instead
/// (mission_planning_scene, mission/mission.hpp) and the monitor checks it
/// moving.
CollisionChecker make_collision_checker(const Scene& scene);

}  // namespace tubewatch
