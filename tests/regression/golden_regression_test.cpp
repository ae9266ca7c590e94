// A many-body golden regression: a fixed small scene with every term (drag, lubrication, contact
// springs, critical-load friction, stress control) whose eta_r, f, Z and final positions are
// pinned. The tolerances sit between round-off and physics, both measured on this scene:
// - a 1-ulp change of the stress or of k_n moved eta_r by 4-7e-7 (relative) and the positions by
//   5e-7 a (RMS), and left f and Z unchanged: other compilers and instruction sets stay inside;
// - k_t = k_n instead of 0.5 k_n moved eta_r by 1.3e-3 and the positions by 2.6e-4 a, and the
//   Coulomb bound mu F_n eta_r by 4 % and the positions by 3.6e-3 a: a physics change fails.
// A change that moves these on purpose remakes the pinned file with `thicken run` on kScene and
// says so in its commit.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "support/cli_runner.hpp"
#include "thicken/io/configuration_file.hpp"
#include "thicken/io/scene_file.hpp"
#include "thicken/scene/initial_configuration.hpp"
#include "thicken/simulation/simulation.hpp"

namespace thicken {
namespace {

constexpr const char* kScene = R"(
[particles]
count = 100
volume_fraction = 0.55
size_ratio = 0.7
small_fraction = 0.5
seed = 7
[control]
mode = "stress"
shear_stress = 20.0
[terms.stokes_drag]
[terms.contact_spring]
normal_stiffness = 1000
[terms.lubrication]
[terms.friction]
mu = 1.0
[integrator]
rtol = 1e-8
[run]
strain = 0.1
output_interval = 0.01
average_from = 0.05
)";

TEST(GoldenRegression, AFrictionalLubricatedSceneKeepsItsViscosityContactsAndPositions) {
  const RunSetup setup = parse_scene(kScene, "golden.toml");
  const auto dir = test::fresh_dir("golden");
  RunOptions options;
  options.output_directory = dir;
  const auto summary = run_simulation(setup, make_initial_configuration(setup, nullptr), options);
  ASSERT_EQ(summary.status, RunStatus::complete);
  EXPECT_NEAR(summary.mean("eta_r"), 33.230044074629156, 2e-5 * 33.23);
  EXPECT_NEAR(summary.mean("f"), 0.6638987239855634, 5e-3);
  EXPECT_NEAR(summary.mean("Z"), 1.0966666666666667, 5e-3);

  const Configuration got = read_configuration_file(dir / "final.xyz");
  const Configuration pinned =
      read_configuration_file(std::filesystem::path(THICKEN_SOURCE_DIR) /
                              "tests/regression/golden/frictional_lubricated_final.xyz");
  ASSERT_EQ(got.particles.size(), pinned.particles.size());
  EXPECT_NEAR(got.strain, pinned.strain, 1e-12);
  double sum = 0.0;
  for (std::size_t i = 0; i < got.particles.size(); ++i)
    sum += got.box  // the nearest image: a sphere may sit on a face of the box
               .separation(pinned.particles.position[i], got.particles.position[i], got.strain)
               .squaredNorm();
  const double rms = std::sqrt(sum / static_cast<double>(got.particles.size()));
  EXPECT_LT(rms, 2e-5) << "RMS distance to the pinned final positions, in a";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace thicken
