// One translation unit per backend instantiates every compiled model (keeps builds parallel).
#pragma once
#include "run.hpp"
#include "setup_scene.hpp"

namespace dem {
void runSerial(const Scene& scene, const SceneSetup& su, const RunOptions& opt);
void runOpenMP(const Scene& scene, const SceneSetup& su, const RunOptions& opt);
void runThreads(const Scene& scene, const SceneSetup& su, const RunOptions& opt);
}  // namespace dem
