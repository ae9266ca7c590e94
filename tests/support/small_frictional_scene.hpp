#pragma once
// A small scene with everything a checkpoint and a stop must carry: 150 spheres under stress
// control with lubrication (CG warm starts), contact springs and critical-load friction (events,
// spring slots), output every 0.01 and checkpointed every 0.05: about a second of work per unit
// strain. The CLI tests of locks, stops and sweeps share it, and the protocol tests give it their
// own [control] and [run] keys.
#include <string>

namespace thicken::test {

// The scene with `control` as the body of [control] and `run` appended to [run].
inline std::string small_frictional_scene_with(const std::string& control, const std::string& run) {
  return R"(
[particles]
count = 150
volume_fraction = 0.5
size_ratio = 0.5
small_fraction = 0.5
seed = 3
[control]
)" + control +
         R"(
[terms.stokes_drag]
[terms.contact_spring]
normal_stiffness = 1000
[terms.lubrication]
[terms.friction]
[run]
output_interval = 0.01
checkpoint_interval = 0.05
)" + run;
}

// At 5 sigma0, sheared by `strain`, averaged from 0.05.
inline std::string small_frictional_scene(const std::string& strain) {
  return small_frictional_scene_with("mode = \"stress\"\nshear_stress = 5.0\n",
                                     "strain = " + strain + "\naverage_from = 0.05\n");
}

}  // namespace thicken::test
