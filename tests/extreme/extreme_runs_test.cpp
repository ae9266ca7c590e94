// Extreme scenes through the whole run (the command line): the volume-fraction range with
// friction up to and past frictional jamming, the size-ratio and particle-number extremes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;

using thicken::test::fresh_dir;
using thicken::test::Result;
using thicken::test::run_cli;

std::string scene(int count, double phi, double alpha, double xi, double stress, double strain,
                  const std::string& run_extra = "") {
  return "[particles]\ncount = " + std::to_string(count) +
         "\nvolume_fraction = " + std::to_string(phi) + "\nsize_ratio = " + std::to_string(alpha) +
         "\nsmall_fraction = " + std::to_string(xi) +
         "\nseed = 1\n[control]\nmode = \"stress\"\nshear_stress = " + std::to_string(stress) +
         "\n[terms.stokes_drag]\n[terms.contact_spring]\nnormal_stiffness = 1e4\n"
         "[terms.friction]\nmu = 1.0\n[run]\nstrain = " +
         std::to_string(strain) + "\noutput_interval = " + std::to_string(strain / 2) + "\n" +
         run_extra;
}

nlohmann::json run_scene(const std::string& name, const std::string& text, int expected_exit) {
  const fs::path d = fresh_dir(name);
  std::ofstream(d / "scene.toml") << text;
  const Result r =
      run_cli("run " + (d / "scene.toml").string() + " -q --out " + (d / "o").string());
  EXPECT_EQ(r.exit_code, expected_exit) << r.output;
  std::ifstream in(d / "o" / "summary.json");
  const auto s = nlohmann::json::parse(in, nullptr, false);
  EXPECT_FALSE(s.is_discarded()) << r.output;
  if (expected_exit == 3) {
    EXPECT_NE(r.output.find("shear-jammed"), std::string::npos) << r.output;
  }
  fs::remove_all(d);
  return s;
}

TEST(ExtremeRuns, ADiluteFrictionalSuspensionFlowsAlmostLikeTheSolvent) {
  const auto s = run_scene("dilute", scene(200, 0.05, 1.0, 1.0, 10.0, 0.05), 0);
  ASSERT_TRUE(s.contains("eta_r"));
  EXPECT_EQ(s["status"], "complete");
  EXPECT_LT(s["eta_r"]["mean"].get<double>(), 1.5);  // drag and rare contacts only
}

TEST(ExtremeRuns, PastFrictionalJammingUnderStressControlIsReportedAsShearJammed) {
  // phi = 0.62 equal spheres with mu = 1 is beyond phi_m (about 0.58): above F* the suspension
  // stops flowing. The run says so (exit code 3), with a checkpoint, instead of failing.
  const auto s =
      run_scene("jammed", scene(100, 0.62, 1.0, 1.0, 10.0, 0.02, "jammed_viscosity = 300\n"), 3);
  EXPECT_EQ(s["status"], "jammed");
  EXPECT_GT(s["jammed"]["eta_r_at_least"].get<double>(), 300);
  EXPECT_LT(s["jammed"]["strain"].get<double>(), 0.02);
}

TEST(ExtremeRuns, SizeRatioOneTenthWithFourThousandParticles) {
  // alpha = 0.1 needs a box wider than four large diameters: N = 4000 (3 large spheres).
  const auto s = run_scene("alpha01", scene(4000, 0.3, 0.1, 0.6, 1.0, 0.01), 0);
  EXPECT_EQ(s["status"], "complete");
  EXPECT_EQ(s["initial_configuration"]["large_count"], 3);
  EXPECT_LT(s["largest_overlap"]["mean"].get<double>(), 0.05);
}

}  // namespace
