#include "thicken/io/scene_file.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>

#include <gtest/gtest.h>

#include "thicken/core/error.hpp"

namespace thicken {
namespace {

// Every key set, to values other than the defaults, so that a read value can be told from a
// default.
constexpr std::string_view base_scene = R"toml(
[particles]
count = 40
volume_fraction = 0.4
size_ratio = 0.5
small_fraction = 0.3
seed = 7
overlap_tolerance = 1e-3

[control]
mode = "rate"
shear_rate = 0.5

[terms.stokes_drag]

[terms.contact_spring]
normal_stiffness = 2e3

[neighbours]
skin = 0.5

[integrator]
method = "adams"
rtol = 1e-5
atol = 1e-9
max_steps = 1000
max_step = 0.1

[run]
strain = 3.0
output_interval = 0.05
average_from = 1.5
average_to = 2.5
trajectory_interval = 0.5
)toml";

// Only the required keys.
constexpr std::string_view minimal_scene = R"toml(
[particles]
count = 10
volume_fraction = 0.3
[control]
mode = "rate"
shear_rate = 1
[terms.stokes_drag]
[run]
strain = 2
)toml";

// text with its one occurrence of from replaced by to (chain calls for several changes).
std::string modified(std::string_view from, std::string_view to,
                     std::string_view text = base_scene) {
  std::string out(text);
  const auto at = out.find(from);
  // A modification that matches nothing (or twice) would test the unmodified scene.
  if (at == std::string::npos || out.find(from, at + 1) != std::string::npos)
    throw std::logic_error("modification target not found exactly once: " + std::string(from));
  return out.replace(at, from.size(), to);
}

// Inside a TEST body gtest's (private) Test::RunSetup hides thicken::RunSetup: tests spell it in
// full.
RunSetup parse(std::string_view text) {
  return parse_scene(text, "test.toml");
}

// Passes when text is refused with an InputError whose message says `key = value`.
::testing::AssertionResult refused(const std::string& text, std::string_view key,
                                   std::string_view value) {
  try {
    parse(text);
  } catch (const InputError& e) {
    const std::string message = e.what();
    const std::string expected = std::string(key) + " = " + std::string(value);
    if (message.find(expected) != std::string::npos) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "message \"" << message << "\" lacks \"" << expected << "\"";
  }
  return ::testing::AssertionFailure() << "the scene was accepted";
}

std::string error_message(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(SceneFile, ReadsEveryKeyOfAFullScene) {
  const thicken::RunSetup s = parse(base_scene);
  const auto& p = std::get<GeneratedParticles>(s.scene.particles);
  EXPECT_EQ(p.count, 40);
  EXPECT_DOUBLE_EQ(p.volume_fraction, 0.4);
  EXPECT_DOUBLE_EQ(p.size_ratio, 0.5);
  EXPECT_DOUBLE_EQ(p.small_fraction, 0.3);
  EXPECT_EQ(p.seed, 7u);
  EXPECT_DOUBLE_EQ(p.overlap_tolerance, 1e-3);
  EXPECT_DOUBLE_EQ(std::get<RateControl>(s.scene.control).shear_rate, 0.5);
  ASSERT_EQ(s.scene.terms.size(), 2u);
  EXPECT_TRUE(std::holds_alternative<StokesDragParams>(s.scene.terms[0]));
  EXPECT_DOUBLE_EQ(std::get<ContactSpringParams>(s.scene.terms[1]).normal_stiffness, 2e3);
  EXPECT_DOUBLE_EQ(s.neighbours.skin, 0.5);
  EXPECT_EQ(s.integrator.method, IntegrationMethod::adams);
  EXPECT_DOUBLE_EQ(s.integrator.rtol, 1e-5);
  EXPECT_DOUBLE_EQ(s.integrator.atol, 1e-9);
  EXPECT_EQ(s.integrator.max_steps, 1000);
  EXPECT_DOUBLE_EQ(s.integrator.max_step, 0.1);
  EXPECT_DOUBLE_EQ(s.strain, 3.0);
  EXPECT_DOUBLE_EQ(s.output.interval, 0.05);
  EXPECT_DOUBLE_EQ(s.output.trajectory_interval, 0.5);
  EXPECT_DOUBLE_EQ(s.average.from, 1.5);
  EXPECT_DOUBLE_EQ(s.average.to, 2.5);
}

TEST(SceneFile, ExampleSceneParsesToTheValuesWritten) {
  const thicken::RunSetup s = read_scene_file(THICKEN_SOURCE_DIR "/examples/default/scene.toml");
  const auto& p = std::get<GeneratedParticles>(s.scene.particles);
  EXPECT_EQ(p.count, 300);
  EXPECT_DOUBLE_EQ(p.volume_fraction, 0.53);
  EXPECT_DOUBLE_EQ(p.size_ratio, 0.25);
  EXPECT_DOUBLE_EQ(p.small_fraction, 0.2);
  EXPECT_EQ(p.seed, 1u);
  EXPECT_DOUBLE_EQ(std::get<StressControl>(s.scene.control).shear_stress, 3.0);
  // Drag, springs, lubrication and friction: the physics the project is for.
  ASSERT_EQ(s.scene.terms.size(), 4u);
  EXPECT_TRUE(std::holds_alternative<StokesDragParams>(s.scene.terms[0]));
  EXPECT_DOUBLE_EQ(std::get<ContactSpringParams>(s.scene.terms[1]).normal_stiffness, 1e4);
  EXPECT_TRUE(std::holds_alternative<LubricationParams>(s.scene.terms[2]));
  EXPECT_DOUBLE_EQ(std::get<FrictionParams>(s.scene.terms[3]).mu, 1.0);
  EXPECT_EQ(s.integrator.method, IntegrationMethod::bdf);
  EXPECT_DOUBLE_EQ(s.integrator.rtol, 1e-3);
  EXPECT_DOUBLE_EQ(s.strain, 1.0);
  EXPECT_DOUBLE_EQ(s.output.interval, 0.01);
  EXPECT_DOUBLE_EQ(s.average.from, 0.5);
  EXPECT_DOUBLE_EQ(s.average.to, 1.0);
  EXPECT_EQ(s.base_directory, std::filesystem::path(THICKEN_SOURCE_DIR "/examples/default"));
}

TEST(SceneFile, CompiledInDefaultSceneIsTheExampleScene) {
  const thicken::RunSetup from_file =
      read_scene_file(THICKEN_SOURCE_DIR "/examples/default/scene.toml");
  EXPECT_EQ(to_json(parse_scene(default_scene_text(), "<default scene>")), to_json(from_file));
}

TEST(SceneFile, DefaultsFillOptionalKeys) {
  const thicken::RunSetup s = parse(minimal_scene);
  const auto& p = std::get<GeneratedParticles>(s.scene.particles);
  EXPECT_EQ(p.count, 10);
  EXPECT_DOUBLE_EQ(p.volume_fraction, 0.3);
  EXPECT_DOUBLE_EQ(p.size_ratio, 0.25);
  EXPECT_DOUBLE_EQ(p.small_fraction, 0.2);
  EXPECT_EQ(p.seed, 1u);
  EXPECT_DOUBLE_EQ(p.overlap_tolerance, 1e-4);
  ASSERT_EQ(s.scene.terms.size(), 1u);  // no [terms.contact_spring]: no spring
  EXPECT_TRUE(std::holds_alternative<StokesDragParams>(s.scene.terms[0]));
  EXPECT_DOUBLE_EQ(s.neighbours.skin, 1.0);
  EXPECT_EQ(s.integrator.method, IntegrationMethod::bdf);
  EXPECT_DOUBLE_EQ(s.integrator.rtol, 1e-3);
  EXPECT_DOUBLE_EQ(s.integrator.atol, 1e-10);
  EXPECT_EQ(s.integrator.max_steps, 500000);
  EXPECT_DOUBLE_EQ(s.integrator.max_step, 0.0);
  EXPECT_DOUBLE_EQ(s.output.interval, 0.01);
  EXPECT_DOUBLE_EQ(s.output.trajectory_interval, 0.0);
  EXPECT_DOUBLE_EQ(s.average.from, 1.0);  // strain / 2
  EXPECT_DOUBLE_EQ(s.average.to, 2.0);    // strain
}

TEST(SceneFile, EmptyContactSpringTableTakesTheDefaultStiffness) {
  const thicken::RunSetup s = parse(modified("normal_stiffness = 2e3\n", ""));
  ASSERT_EQ(s.scene.terms.size(), 2u);
  EXPECT_DOUBLE_EQ(std::get<ContactSpringParams>(s.scene.terms[1]).normal_stiffness, 1e4);
}

// Left out, the output interval is the whole fraction of the strain nearest to 0.01.
TEST(SceneFile, DefaultOutputIntervalDividesTheStrain) {
  const auto interval = [](const char* strain) {
    return parse(modified("strain = 2", strain, minimal_scene)).output.interval;
  };
  EXPECT_DOUBLE_EQ(interval("strain = 0.004"), 0.004);
  EXPECT_DOUBLE_EQ(interval("strain = 0.015"), 0.0075);
  EXPECT_DOUBLE_EQ(interval("strain = 1e17"), 1e11);
}

TEST(SceneFile, FloatKeysAcceptIntegers) {
  const thicken::RunSetup s = parse(modified("shear_rate = 0.5", "shear_rate = 2"));
  EXPECT_DOUBLE_EQ(std::get<RateControl>(s.scene.control).shear_rate, 2.0);
}

TEST(SceneFile, TheKrylovConvergenceFactorIsReadAndRangeChecked) {
  const std::string base = modified("max_step = 0.1", "max_step = 0.1\nlinear_convergence = 0.05");
  const thicken::RunSetup s = parse(base);
  EXPECT_DOUBLE_EQ(s.integrator.linear_convergence, 0.05);
  EXPECT_DOUBLE_EQ(parse(minimal_scene).integrator.linear_convergence, 0.5);
  EXPECT_TRUE(refused(modified("linear_convergence = 0.05", "linear_convergence = 0", base),
                      "integrator.linear_convergence", "0"));
  EXPECT_TRUE(refused(modified("linear_convergence = 0.05", "linear_convergence = 1.5", base),
                      "integrator.linear_convergence", "1.5"));
}

TEST(SceneFile, RefusesUnknownKeys) {
  EXPECT_TRUE(
      refused(modified("\n[particles]", "colour = \"red\"\n[particles]"), "colour", "\"red\""));
  EXPECT_TRUE(refused(modified("[neighbours]", "[output]\n[neighbours]"), "output", "(a table)"));
  EXPECT_TRUE(refused(modified("seed = 7", "seed = 7\ncolour = 3"), "particles.colour", "3"));
  EXPECT_TRUE(refused(modified("normal_stiffness = 2e3", "normal_stiffness = 2e3\nmu = 1e3"),
                      "terms.contact_spring.mu", "1e3"));
  EXPECT_TRUE(refused(modified("[terms.stokes_drag]\n", "[terms.stokes_drag]\neta = 1\n"),
                      "terms.stokes_drag.eta", "1"));
  EXPECT_TRUE(refused(modified("skin = 0.5", "skin = 0.5\nevery = 10"), "neighbours.every", "10"));
  EXPECT_TRUE(refused(modified("rtol = 1e-5", "rtol = 1e-5\norder = 2"), "integrator.order", "2"));
  EXPECT_TRUE(refused(modified("strain = 3.0", "strain = 3.0\nsteps = 2"), "run.steps", "2"));
}

TEST(SceneFile, UnknownTermErrorListsTheKnownTerms) {
  const std::string text =
      modified("[terms.stokes_drag]\n", "[terms.stokes_drag]\n[terms.electrostatic]\n");
  EXPECT_TRUE(refused(text, "terms.electrostatic", "(a table)"));
  EXPECT_NE(error_message(text).find("stokes_drag, contact_spring, lubrication"), std::string::npos)
      << error_message(text);
}

TEST(SceneFile, RefusesMissingRequiredKeys) {
  EXPECT_TRUE(refused(modified("strain = 3.0\n", ""), "run.strain", "(missing)"));
  EXPECT_TRUE(refused(modified("mode = \"rate\"\n", ""), "control.mode", "(missing)"));
  EXPECT_TRUE(refused(modified("shear_rate = 0.5\n", ""), "control.shear_rate", "(missing)"));
  EXPECT_TRUE(refused(modified("count = 40\n", ""), "particles.count", "(missing)"));
  EXPECT_TRUE(
      refused(modified("volume_fraction = 0.4\n", ""), "particles.volume_fraction", "(missing)"));
  EXPECT_TRUE(refused(modified("[terms.stokes_drag]\n", ""), "terms.stokes_drag", "(missing)"));
  EXPECT_TRUE(refused(modified("[terms.stokes_drag]\n", "", minimal_scene), "terms.stokes_drag",
                      "(missing)"));  // no [terms] at all
  EXPECT_TRUE(refused(modified("[run]\nstrain = 2\n", "", minimal_scene), "run", "(missing)"));
  EXPECT_TRUE(refused(modified("[control]\nmode = \"rate\"\nshear_rate = 1\n", "", minimal_scene),
                      "control", "(missing)"));
}

TEST(SceneFile, RefusesWrongTypes) {
  EXPECT_TRUE(refused(modified("count = 40", "count = 2.5"), "particles.count",
                      "2.5 (a floating-point number)"));
  EXPECT_TRUE(
      refused(modified("count = 40", "count = \"10\""), "particles.count", "\"10\" (a string)"));
  EXPECT_TRUE(
      refused(modified("method = \"adams\"", "method = 3"), "integrator.method", "3 (an integer)"));
  EXPECT_TRUE(
      refused(modified("strain = 3.0", "strain = \"3\""), "run.strain", "\"3\" (a string)"));
  EXPECT_TRUE(
      refused(modified("skin = 0.5", "skin = true"), "neighbours.skin", "true (a boolean)"));
  EXPECT_TRUE(refused(modified("\n[particles]", "neighbours = 1\n[particles]", minimal_scene),
                      "neighbours", "1 (an integer)"));
}

TEST(SceneFile, RefusesOutOfRangeValues) {
  EXPECT_TRUE(refused(modified("normal_stiffness = 2e3", "normal_stiffness = -1"),
                      "terms.contact_spring.normal_stiffness", "-1"));
  EXPECT_TRUE(refused(modified("volume_fraction = 0.4", "volume_fraction = 1.0"),
                      "particles.volume_fraction", "1.0"));
  EXPECT_TRUE(refused(modified("volume_fraction = 0.4", "volume_fraction = 0.74"),
                      "particles.volume_fraction", "0.74"));
  EXPECT_TRUE(refused(modified("count = 40", "count = 0"), "particles.count", "0"));
  EXPECT_TRUE(refused(modified("count = 40", "count = 3000000000"), "particles.count",
                      "3000000000"));  // beyond int
  EXPECT_TRUE(refused(modified("small_fraction = 0.3", "small_fraction = 1.5"),
                      "particles.small_fraction", "1.5"));
  EXPECT_TRUE(refused(modified("size_ratio = 0.5", "size_ratio = 0"), "particles.size_ratio", "0"));
  EXPECT_TRUE(refused(modified("seed = 7", "seed = -1"), "particles.seed", "-1"));
  EXPECT_TRUE(refused(modified("overlap_tolerance = 1e-3", "overlap_tolerance = 0.0"),
                      "particles.overlap_tolerance", "0.0"));
  EXPECT_TRUE(refused(modified("shear_rate = 0.5", "shear_rate = 0"), "control.shear_rate", "0"));
  EXPECT_TRUE(
      refused(modified("mode = \"rate\"", "mode = \"strain\""), "control.mode", "\"strain\""));
  // Each control mode refuses the other mode's key, and requires its own.
  EXPECT_TRUE(
      refused(modified("mode = \"rate\"", "mode = \"stress\""), "control.shear_rate", "0.5"));
  EXPECT_TRUE(refused(modified("mode = \"rate\"\nshear_rate = 0.5", "mode = \"stress\""),
                      "control.shear_stress", "(missing)"));
  EXPECT_TRUE(refused(modified("shear_rate = 0.5", "shear_rate = 0.5\nshear_stress = 2"),
                      "control.shear_stress", "2"));
  EXPECT_TRUE(
      refused(modified("mode = \"rate\"\nshear_rate = 0.5", "mode = \"stress\"\nshear_stress = -1"),
              "control.shear_stress", "-1"));
  EXPECT_TRUE(refused(modified("skin = 0.5", "skin = 0"), "neighbours.skin", "0"));
  EXPECT_TRUE(
      refused(modified("method = \"adams\"", "method = \"rk4\""), "integrator.method", "\"rk4\""));
  EXPECT_TRUE(refused(modified("rtol = 1e-5", "rtol = 0"), "integrator.rtol", "0"));
  EXPECT_TRUE(refused(modified("atol = 1e-9", "atol = -1e-9"), "integrator.atol", "-1e-9"));
  // Values beyond the range the code runs in are refused up front, not met with NaN later.
  EXPECT_TRUE(refused(modified("atol = 1e-9", "atol = 1e300"), "integrator.atol", "1e300"));
  EXPECT_TRUE(
      refused(modified("count = 10", "count = 10\noverlap_tolerance = 1e300", minimal_scene),
              "particles.overlap_tolerance", "1e300"));
  EXPECT_TRUE(
      refused(modified("shear_rate = 0.5", "shear_rate = 1e300"), "control.shear_rate", "1e300"));
  EXPECT_TRUE(
      refused(modified("shear_rate = 0.5", "shear_rate = 1e-300"), "control.shear_rate", "1e-300"));
  EXPECT_TRUE(refused(modified("normal_stiffness = 2e3", "normal_stiffness = 1e300"),
                      "terms.contact_spring.normal_stiffness", "1e300"));
  EXPECT_TRUE(refused(modified("max_steps = 1000", "max_steps = 0"), "integrator.max_steps", "0"));
  EXPECT_TRUE(
      refused(modified("max_step = 0.1", "max_step = -0.1"), "integrator.max_step", "-0.1"));
  EXPECT_TRUE(refused(modified("strain = 3.0", "strain = 0"), "run.strain", "0"));
  EXPECT_TRUE(refused(modified("average_from = 1.5", "average_from = 2.6"), "run.average_to",
                      "2.5"));  // from > to
  EXPECT_TRUE(refused(modified("average_to = 2.5", "average_to = 3.5"), "run.average_to", "3.5"));
  EXPECT_TRUE(
      refused(modified("average_from = 1.5", "average_from = -1"), "run.average_from", "-1"));
  EXPECT_TRUE(refused(modified("output_interval = 0.05", "output_interval = 4"),
                      "run.output_interval", "4"));
  EXPECT_TRUE(refused(modified("trajectory_interval = 0.5", "trajectory_interval = -1"),
                      "run.trajectory_interval", "-1"));
  // Every output interval spans the same strain and the last row sits at run.strain; the count of
  // rows is bounded (no run that only writes rows, no overflow of the count).
  EXPECT_TRUE(refused(modified("output_interval = 0.05", "output_interval = 0.4"),
                      "run.output_interval", "0.4"));
  EXPECT_TRUE(refused(modified("output_interval = 0.05", "output_interval = 1e-300"),
                      "run.output_interval", "1e-300"));
  EXPECT_TRUE(refused(modified("output_interval = 0.05", "output_interval = 1e-6"),
                      "run.output_interval", "1e-06"));
  EXPECT_NO_THROW(parse(modified("output_interval = 0.05", "output_interval = 3e-6")));
  // A mixture whose count rounds one species away would be another composition.
  const std::string tiny = modified("count = 10", "count = 300\nsize_ratio = 0.05", minimal_scene);
  EXPECT_TRUE(refused(tiny, "particles.count", "300"));
  try {
    parse(tiny);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("an integer >= 1001"), std::string::npos) << e.what();
  }
}

TEST(SceneFile, RefusesNanAndInfinity) {
  EXPECT_TRUE(refused(modified("volume_fraction = 0.4", "volume_fraction = nan"),
                      "particles.volume_fraction", "nan"));
  EXPECT_TRUE(refused(modified("strain = 3.0", "strain = inf"), "run.strain", "inf"));
  EXPECT_TRUE(refused(modified("normal_stiffness = 2e3", "normal_stiffness = +inf"),
                      "terms.contact_spring.normal_stiffness", "+inf"));
}

TEST(SceneFile, ErrorNamesTheOriginAndLineAndTheRule) {
  // count is on line 3 of base_scene (it starts with a newline).
  const std::string message = error_message(modified("count = 40", "count = 0"));
  EXPECT_NE(message.find("test.toml, line 3"), std::string::npos) << message;
  EXPECT_NE(message.find("an integer >= 1"), std::string::npos) << message;
}

TEST(SceneFile, RefusesGeneratorKeysTogetherWithFile) {
  const std::string text = modified("seed = 7", "seed = 7\nfile = \"final.xyz\"");
  EXPECT_TRUE(refused(text, "particles.file", "\"final.xyz\""));
  EXPECT_NE(error_message(text).find("particles.count"), std::string::npos) << error_message(text);
}

constexpr std::string_view generator_keys =
    "count = 40\nvolume_fraction = 0.4\nsize_ratio = 0.5\nsmall_fraction = 0.3\nseed = 7\n"
    "overlap_tolerance = 1e-3\n";

TEST(SceneFile, FileSourceIsResolvedAgainstTheBaseDirectory) {
  const std::string relative = modified(generator_keys, "file = \"start.xyz\"\n");
  EXPECT_EQ(std::get<ParticlesFromFile>(parse(relative).scene.particles).path, "start.xyz");
  const thicken::RunSetup based = parse_scene(relative, "test.toml", "/data/run");
  EXPECT_EQ(std::get<ParticlesFromFile>(based.scene.particles).path, "/data/run/start.xyz");
  EXPECT_EQ(based.base_directory, std::filesystem::path("/data/run"));
  const std::string absolute = modified(generator_keys, "file = \"/abs/start.xyz\"\n");
  EXPECT_EQ(
      std::get<ParticlesFromFile>(parse_scene(absolute, "t", "/data/run").scene.particles).path,
      "/abs/start.xyz");
  EXPECT_TRUE(refused(modified(generator_keys, "file = \"\"\n"), "particles.file", "\"\""));
  EXPECT_TRUE(refused(modified(generator_keys, "file = 3\n"), "particles.file", "3 (an integer)"));
}

TEST(SceneFile, ReadSceneFileResolvesAgainstTheFilesDirectory) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / "thicken_scene_file_test";
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "scene.toml";
  std::ofstream(file) << modified(generator_keys, "file = \"start.xyz\"\n");
  const thicken::RunSetup s = read_scene_file(file);
  EXPECT_EQ(std::get<ParticlesFromFile>(s.scene.particles).path, (dir / "start.xyz").string());
  std::filesystem::remove_all(dir);
}

TEST(SceneFile, ReadSceneFileNamesAMissingFile) {
  const std::string path = "/nonexistent/thicken/scene.toml";
  try {
    read_scene_file(path);
    FAIL() << "a missing file was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(SceneFile, SyntaxErrorNamesOriginAndLine) {
  // skin is on line 20 of base_scene.
  const std::string message = error_message(modified("skin = 0.5", "skin = = 0.5"));
  EXPECT_NE(message.find("test.toml, line 20"), std::string::npos) << message;
}

TEST(SceneFile, JsonEchoHasEveryKeyResolved) {
  const nlohmann::json j = to_json(parse(minimal_scene));
  EXPECT_EQ(j["particles"]["count"], 10);
  EXPECT_EQ(j["particles"]["size_ratio"], 0.25);
  EXPECT_EQ(j["particles"]["small_fraction"], 0.2);
  EXPECT_EQ(j["particles"]["seed"], 1);
  EXPECT_EQ(j["particles"]["overlap_tolerance"], 1e-4);
  EXPECT_EQ(j["control"]["mode"], "rate");
  EXPECT_EQ(j["control"]["shear_rate"], 1.0);
  EXPECT_EQ(j["terms"], nlohmann::json({{"stokes_drag", nlohmann::json::object()}}));
  EXPECT_EQ(j["neighbours"]["skin"], 1.0);
  EXPECT_EQ(j["integrator"]["method"], "bdf");
  for (const char* key : {"rtol", "atol", "max_steps", "max_step", "linear_convergence"})
    EXPECT_TRUE(j["integrator"].contains(key)) << key;
  EXPECT_EQ(j["run"]["strain"], 2.0);
  EXPECT_EQ(j["run"]["output_interval"], 0.01);
  EXPECT_EQ(j["run"]["average_from"], 1.0);
  EXPECT_EQ(j["run"]["average_to"], 2.0);
  EXPECT_EQ(j["run"]["trajectory_interval"], 0.0);
}

TEST(SceneFile, JsonEchoOfTheDefaultScene) {
  const nlohmann::json j = to_json(parse_scene(default_scene_text(), "<default scene>"));
  for (const char* table : {"particles", "control", "terms", "neighbours", "integrator", "run"})
    EXPECT_TRUE(j.contains(table)) << table;
  EXPECT_EQ(j["terms"]["contact_spring"]["normal_stiffness"], 1e4);
  EXPECT_TRUE(j["terms"]["stokes_drag"].is_object());
  EXPECT_EQ(j["particles"]["volume_fraction"], 0.53);
}

TEST(SceneFile, JsonEchoOfAFileSource) {
  const std::string text = modified(generator_keys, "file = \"start.xyz\"\n");
  EXPECT_EQ(to_json(parse_scene(text, "t", "/d"))["particles"],
            nlohmann::json({{"file", "/d/start.xyz"}}));
}

}  // namespace
}  // namespace thicken

namespace thicken {
namespace {

// A stress-controlled, lubricated, frictional scene; with() edits it in one place.
constexpr const char* kStressScene = R"(
[particles]
count = 100
volume_fraction = 0.5
[control]
mode = "stress"
shear_stress = 3.5
[terms.stokes_drag]
[terms.contact_spring]
[terms.lubrication]
delta = 1e-4
max_gap = 0.3
[terms.friction]
mu = 0.5
coulomb_bound = "mu_fn"
[force_balance]
solver = "ldlt"
cg_tolerance = 1e-10
[integrator]
restart = "every_event"
[run]
strain = 1
)";

std::string with(const std::string& from, const std::string& to) {
  std::string t = kStressScene;
  const auto at = t.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) t.replace(at, from.size(), to);
  return t;
}

TEST(SceneFile, StressControlLubricationFrictionAndForceBalanceParse) {
  const RunSetup s = parse_scene(kStressScene, "test.toml");
  ASSERT_TRUE(std::holds_alternative<StressControl>(s.scene.control));
  EXPECT_EQ(std::get<StressControl>(s.scene.control).shear_stress, 3.5);
  ASSERT_EQ(s.scene.terms.size(), 4u);
  const auto& lub = std::get<LubricationParams>(s.scene.terms[2]);
  EXPECT_EQ(lub.delta, 1e-4);
  EXPECT_EQ(lub.max_gap, 0.3);
  EXPECT_EQ(lub.contact_relaxation_time, 0.0);  // the gap clamped in contact, by default
  const auto dashpot =
      parse_scene(with("max_gap = 0.3", "max_gap = 0.3\ncontact_relaxation_time = 1e-3"), "t.toml");
  EXPECT_EQ(std::get<LubricationParams>(dashpot.scene.terms[2]).contact_relaxation_time, 1e-3);
  EXPECT_EQ(to_json(dashpot)["terms"]["lubrication"]["contact_relaxation_time"], 1e-3);
  const auto& friction = std::get<FrictionParams>(s.scene.terms[3]);
  EXPECT_EQ(friction.mu, 0.5);
  EXPECT_EQ(friction.bound, CoulombBound::normal_load);
  EXPECT_EQ(s.force_balance.solver, LinearSolverKind::ldlt);
  EXPECT_EQ(s.force_balance.cg_tolerance, 1e-10);
  EXPECT_EQ(s.integrator.restart, RestartPolicy::every_event);
  const auto json = to_json(s);
  EXPECT_EQ(json["control"]["mode"], "stress");
  EXPECT_EQ(json["terms"]["lubrication"]["delta"], 1e-4);
  EXPECT_EQ(json["terms"]["friction"]["coulomb_bound"], "mu_fn");
  EXPECT_EQ(json["force_balance"]["solver"], "ldlt");
  EXPECT_EQ(json["integrator"]["restart"], "every_event");
}

// Not given, the Coulomb bound is the critical-load model's mu (F_n - F*) (docs/model.md M6).
TEST(SceneFile, CoulombBoundDefaultsToTheExcessLoad) {
  std::string t = with("coulomb_bound = \"mu_fn\"\n", "");
  const RunSetup s = parse_scene(t, "test.toml");
  EXPECT_EQ(std::get<FrictionParams>(s.scene.terms[3]).bound, CoulombBound::excess_load);
  EXPECT_EQ(to_json(s)["terms"]["friction"]["coulomb_bound"], "mu_fn_minus_fstar");
}

// Not given, both CG tolerances follow rtol (a velocity error of 0.01 rtol); given, they are kept.
TEST(SceneFile, CgTolerancesDefaultToAHundredthOfRtol) {
  const std::string derived = with("cg_tolerance = 1e-10\n", "");
  const RunSetup d = parse_scene(derived, "test.toml");
  EXPECT_DOUBLE_EQ(d.force_balance.cg_tolerance, 0.01 * d.integrator.rtol);
  EXPECT_DOUBLE_EQ(d.force_balance.cg_probe_tolerance, 0.01 * d.integrator.rtol);
  std::string tight_text = derived;
  tight_text.insert(tight_text.find("restart"), "rtol = 1e-6\n");
  const RunSetup tight = parse_scene(tight_text, "test.toml");
  EXPECT_DOUBLE_EQ(tight.force_balance.cg_tolerance, 1e-8);
  const RunSetup given = parse_scene(kStressScene, "test.toml");
  EXPECT_DOUBLE_EQ(given.force_balance.cg_tolerance, 1e-10);
  EXPECT_DOUBLE_EQ(given.force_balance.cg_probe_tolerance, 0.01 * given.integrator.rtol);
  const RunSetup both =
      parse_scene(with("cg_tolerance = 1e-10", "cg_probe_tolerance = 1e-3"), "test.toml");
  EXPECT_DOUBLE_EQ(both.force_balance.cg_probe_tolerance, 1e-3);
}

// Frozen probes solve their changes with the lagged factor unless told to use CG.
TEST(SceneFile, ProbeSolveDefaultsToTheLaggedFactor) {
  EXPECT_EQ(parse_scene(kStressScene, "test.toml").force_balance.probe_solve,
            ProbeSolve::lagged_factor);
  const RunSetup cg =
      parse_scene(with("cg_tolerance = 1e-10", "probe_solve = \"cg\""), "test.toml");
  EXPECT_EQ(cg.force_balance.probe_solve, ProbeSolve::cg);
  EXPECT_EQ(to_json(cg)["force_balance"]["probe_solve"], "cg");
  EXPECT_TRUE(refused(with("cg_tolerance = 1e-10", "probe_solve = \"exact\""),
                      "force_balance.probe_solve", "\"exact\""));
}

// The lagged factor's precision: automatic unless told, named in the echo, checked by name.
TEST(SceneFile, FrictionWithMuZeroIsNoTermAndNeedsTheContactSpring) {
  const RunSetup none = parse_scene(with("mu = 0.5", "mu = 0"), "test.toml");
  for (const auto& t : none.scene.terms) EXPECT_FALSE(std::holds_alternative<FrictionParams>(t));
  EXPECT_TRUE(refused(with("[terms.contact_spring]\n", ""), "terms.friction", "(a table)"));
}

TEST(SceneFile, RefusesBadLubricationFrictionAndForceBalanceValues) {
  EXPECT_TRUE(refused(with("delta = 1e-4", "delta = 0"), "terms.lubrication.delta", "0"));
  EXPECT_TRUE(refused(with("max_gap = 0.3", "max_gap = -1"), "terms.lubrication.max_gap", "-1"));
  EXPECT_TRUE(refused(with("max_gap = 0.3", "range = 1"), "terms.lubrication.range", "1"));
  EXPECT_TRUE(refused(with("max_gap = 0.3", "contact_relaxation_time = -1e-3"),
                      "terms.lubrication.contact_relaxation_time", "-1e-3"));
  // The contact dashpot is 4 k_n t_r: it needs the contact spring.
  EXPECT_TRUE(refused(with("[terms.contact_spring]\n[terms.lubrication]\n",
                           "[terms.lubrication]\ncontact_relaxation_time = 1e-3\n"),
                      "terms.lubrication", "(contact_relaxation_time > 0)"));
  EXPECT_TRUE(refused(with("mu = 0.5", "mu = -1"), "terms.friction.mu", "-1"));
  EXPECT_TRUE(refused(with("mu = 0.5", "mu = 0.5\ncritical_load = 0"),
                      "terms.friction.critical_load", "0"));
  EXPECT_TRUE(refused(with("\"mu_fn\"", "\"mu\""), "terms.friction.coulomb_bound", "\"mu\""));
  EXPECT_TRUE(
      refused(with("mu = 0.5", "mu = 0.5\nhysteresis = 0.5"), "terms.friction.hysteresis", "0.5"));
  EXPECT_TRUE(
      refused(with("solver = \"ldlt\"", "solver = \"lu\""), "force_balance.solver", "\"lu\""));
  EXPECT_TRUE(
      refused(with("cg_tolerance = 1e-10", "cg_tolerance = 2"), "force_balance.cg_tolerance", "2"));
  EXPECT_TRUE(refused(with("\"every_event\"", "\"never\""), "integrator.restart", "\"never\""));
}

}  // namespace
}  // namespace thicken
