// The pair probe's set-up (host only; kind = "probe", ProbeSpec in src/scene.hpp): the two bodies
// at the start of the path, the partner plane, the domain and the path's length. Frame: the
// moving particle approaches its partner along -y; the partner is a fixed sphere centred at the
// origin (gid 0; the moving particle is gid 1) or the plane y = 0 with normal +y (the moving
// particle is gid 0); the tangential displacement is along +x (docs/probe.md).
#pragma once
#include "scene.hpp"

namespace dem {

struct SceneSetup;

/// Fill out.init, out.walls, out.domain and out.end_time (the path's duration) for a probe scene.
void setupProbe(const Scene& s, SceneSetup& out);

}  // namespace dem
