// Checkpoint files: exact round trip, refusal of damaged files, atomic replacement.
#include "thicken/io/checkpoint_file.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/cli_runner.hpp"
#include "thicken/core/error.hpp"
#include "thicken/io/statistics_json.hpp"

namespace thicken {
namespace {

namespace fs = std::filesystem;

Checkpoint example() {
  Checkpoint c;
  c.scene_text = "[run]\nstrain = 1\n";
  c.scene_origin = "scene.toml";
  c.scene_base_directory = "/somewhere";
  c.initial_report = {{"source", "generated"}};
  c.configuration.box = LeesEdwardsBox(7.5);
  c.configuration.strain = 0.30000000000000004;
  c.configuration.time = 12.25;
  c.configuration.particles.add(Vec3(0.1, 0.2, 0.3), 1.0, Species::small);
  c.configuration.particles.add(Vec3(1.0 / 3.0, -2.0, 9.0), 4.0, Species::large);
  c.dynamics.coordinates = {0.1, 0.2, 0.3, 1.0 / 3.0, -2.0, 9.0, 0.30000000000000004};
  c.dynamics.frictional_pairs = {{0, 1}};
  c.dynamics.frictional_states = {FrictionState::sliding};
  c.dynamics.springs = {1e-3, -2e-300, 5e-17};
  c.dynamics.events.friction_on = 7;
  c.dynamics.time_split.solve = 0.5;
  c.dynamics.neighbour_builds = 3;
  c.run_start_strain = 0.1;
  c.next_output = 21;
  c.next_frame = 0.4;
  c.next_contact_snapshot = 2;
  c.last_output_time = 12.0;
  c.window_samples["eta_r"] = {1.5, 2.5, 3.141592653589793};
  c.integrator.steps = 1234;
  c.integrator.restarts = 5;
  c.force_balance.cg_iterations = 99;
  c.wall_seconds = 1.75;
  c.timeseries_bytes = 4096;
  c.trajectory_bytes = 0;
  return c;
}

TEST(CheckpointFile, RoundTripsEveryFieldExactly) {
  const Checkpoint c = example();
  const Checkpoint d = decode_checkpoint(encode_checkpoint(c), "test");
  EXPECT_EQ(d.scene_text, c.scene_text);
  EXPECT_EQ(d.scene_origin, c.scene_origin);
  EXPECT_EQ(d.scene_base_directory, c.scene_base_directory);
  EXPECT_EQ(d.initial_report, c.initial_report);
  EXPECT_EQ(d.configuration.box.edge(), 7.5);
  EXPECT_EQ(d.configuration.strain, c.configuration.strain);
  EXPECT_EQ(d.configuration.time, 12.25);
  ASSERT_EQ(d.configuration.particles.size(), 2u);
  EXPECT_EQ(d.configuration.particles.position[1], c.configuration.particles.position[1]);
  EXPECT_EQ(d.configuration.particles.radius[1], 4.0);
  EXPECT_EQ(d.configuration.particles.species[1], Species::large);
  EXPECT_EQ(d.dynamics.coordinates, c.dynamics.coordinates);
  EXPECT_EQ(d.dynamics.frictional_pairs, c.dynamics.frictional_pairs);
  EXPECT_EQ(d.dynamics.frictional_states, c.dynamics.frictional_states);
  EXPECT_EQ(d.dynamics.springs, c.dynamics.springs);  // bit for bit, subnormals included
  EXPECT_EQ(d.dynamics.events.friction_on, 7);
  EXPECT_EQ(d.dynamics.time_split.solve, 0.5);
  EXPECT_EQ(d.dynamics.neighbour_builds, 3);
  EXPECT_EQ(d.run_start_strain, 0.1);
  EXPECT_EQ(d.next_output, 21);
  EXPECT_EQ(d.next_frame, 0.4);
  EXPECT_EQ(d.next_contact_snapshot, 2u);
  EXPECT_EQ(d.last_output_time, 12.0);
  EXPECT_EQ(d.window_samples, c.window_samples);
  EXPECT_EQ(d.integrator.steps, 1234);
  EXPECT_EQ(d.integrator.restarts, 5);
  EXPECT_EQ(d.force_balance.cg_iterations, 99);
  EXPECT_EQ(d.wall_seconds, 1.75);
  EXPECT_EQ(d.timeseries_bytes, 4096u);
  EXPECT_FALSE(d.complete);
}

// Distinct values in every field a statistics struct declares (core/fields.hpp).
template <class S>
S numbered(double start) {
  S s;
  double v = start;
  for_each_field<S>([&](const auto& field) {
    using T = std::remove_reference_t<decltype(s.*field.member)>;
    s.*field.member = static_cast<T>(v);
    v += 1.0;
  });
  return s;
}

template <class S>
void expect_same_fields(const S& a, const S& b) {
  for_each_field<S>(
      [&](const auto& field) { EXPECT_EQ(a.*field.member, b.*field.member) << field.name; });
}

TEST(CheckpointFile, RoundTripsEveryDeclaredCounter) {
  Checkpoint c = example();
  c.integrator = numbered<IntegratorStatistics>(1);
  c.force_balance = numbered<ResistanceSolverStatistics>(101);
  c.dynamics.events = numbered<FrictionEventCounts>(201);
  c.dynamics.time_split = numbered<DynamicsTimeSplit>(301.5);
  const Checkpoint d = decode_checkpoint(encode_checkpoint(c), "test");
  expect_same_fields(d.integrator, c.integrator);
  expect_same_fields(d.force_balance, c.force_balance);
  expect_same_fields(d.dynamics.events, c.dynamics.events);
  expect_same_fields(d.dynamics.time_split, c.dynamics.time_split);
}

TEST(CheckpointFile, SumsAddCountersAndKeepTheLastMatrixSize) {
  const auto a = numbered<ResistanceSolverStatistics>(1);
  auto b = numbered<ResistanceSolverStatistics>(20);
  const auto s = a + b;
  EXPECT_EQ(s.matrix_setups, a.matrix_setups + b.matrix_setups);
  EXPECT_EQ(s.solve_seconds, a.solve_seconds + b.solve_seconds);
  EXPECT_EQ(s.matrix_non_zeros, b.matrix_non_zeros);
  b.matrix_non_zeros = 0;  // a resumed process that has assembled nothing yet
  EXPECT_EQ((a + b).matrix_non_zeros, a.matrix_non_zeros);
  const auto i = numbered<IntegratorStatistics>(1) + numbered<IntegratorStatistics>(10);
  EXPECT_EQ(i.steps, 11);
  EXPECT_EQ(i.restarts, 10 + 19);
}

// c encoded as the format before matrix_setups wrote it: matrix setups in "factorizations", and
// in "symbolic_analyses" the direct solvers' pattern analyses or cg's factors.
std::string with_older_solver_counters(const Checkpoint& c, long setups, long symbolic) {
  const std::string bytes = encode_checkpoint(c);
  std::size_t body = 0;
  for (int line = 0; line < 4; ++line) body = bytes.find('\n', body) + 1;
  auto doc = nlohmann::json::from_cbor(bytes.substr(body));
  auto& fb = doc["driver"]["force_balance"];
  for (const char* key : {"matrix_setups", "factorizations", "pattern_analyses"}) fb.erase(key);
  fb["factorizations"] = setups;
  fb["symbolic_analyses"] = symbolic;
  const auto cbor = nlohmann::json::to_cbor(doc);
  const std::string data(cbor.begin(), cbor.end());
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a, as the header's checksum
  for (const char ch : data) h = (h ^ static_cast<unsigned char>(ch)) * 0x100000001b3ULL;
  char digits[17];
  std::snprintf(digits, sizeof digits, "%016llx", static_cast<unsigned long long>(h));
  return "thicken checkpoint\nformat 1\nbytes " + std::to_string(data.size()) + "\nfnv1a64 " +
         digits + "\n" + data;
}

TEST(CheckpointFile, ReadsTheSolverCountersOfAnOlderCheckpoint) {
  Checkpoint c = example();
  c.force_balance.solves = 40;
  c.force_balance.cg_iterations = 99;  // a cg run: symbolic_analyses counted its factors
  Checkpoint d = decode_checkpoint(with_older_solver_counters(c, 30, 4), "cg");
  EXPECT_EQ(d.force_balance.matrix_setups, 30);
  EXPECT_EQ(d.force_balance.factorizations, 4);
  EXPECT_EQ(d.force_balance.pattern_analyses, 0);
  EXPECT_EQ(d.force_balance.solves, 40);
  c.force_balance.cg_iterations = 0;  // a direct solver: one factor per setup
  d = decode_checkpoint(with_older_solver_counters(c, 30, 2), "ldlt");
  EXPECT_EQ(d.force_balance.matrix_setups, 30);
  EXPECT_EQ(d.force_balance.factorizations, 30);
  EXPECT_EQ(d.force_balance.pattern_analyses, 2);
}

std::string refusal(const std::string& bytes) {
  try {
    decode_checkpoint(bytes, "ck.bin");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(CheckpointFile, RefusesEveryTruncationWithAClearError) {
  const std::string bytes = encode_checkpoint(example());
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const std::string why = refusal(bytes.substr(0, n));
    ASSERT_NE(why, "(accepted)") << "a checkpoint cut to " << n << " bytes was accepted";
    ASSERT_NE(why.find("ck.bin"), std::string::npos) << why;
  }
  EXPECT_NE(refusal(bytes.substr(0, bytes.size() - 10)).find("truncated"), std::string::npos);
}

TEST(CheckpointFile, RefusesAChangedByteOtherFilesAndOtherFormats) {
  std::string bytes = encode_checkpoint(example());
  std::string flipped = bytes;
  flipped[bytes.size() - 20] ^= 0x40;
  EXPECT_NE(refusal(flipped).find("checksum"), std::string::npos) << refusal(flipped);
  EXPECT_NE(refusal("strain,time\n0,0\n").find("does not start with"), std::string::npos);
  std::string other = bytes;
  other.replace(other.find("format 1"), 8, "format 9");
  EXPECT_NE(refusal(other).find("format 9"), std::string::npos) << refusal(other);
}

TEST(CheckpointFile, RefusesAValidFileWithInconsistentContents) {
  Checkpoint c = example();
  c.dynamics.coordinates.pop_back();  // no longer 3 N + 1
  EXPECT_NE(refusal(encode_checkpoint(c)).find("coordinates"), std::string::npos);
  c = example();
  c.configuration.box = LeesEdwardsBox(1.0);
  c.dynamics.springs.pop_back();
  EXPECT_NE(refusal(encode_checkpoint(c)).find("frictional_pairs"), std::string::npos);
}

// Found by the checkpoint fuzzer: a NaN coordinate passed the checks and would only have
// surfaced as a failed run after the resume.
TEST(CheckpointFile, RefusesNonFiniteCoordinatesSpringsAndTimes) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Checkpoint c = example();
  c.dynamics.coordinates[4] = nan;
  EXPECT_NE(refusal(encode_checkpoint(c)).find("coordinates"), std::string::npos);
  c = example();
  c.dynamics.springs[2] = -inf;
  EXPECT_NE(refusal(encode_checkpoint(c)).find("springs"), std::string::npos);
  c = example();
  c.configuration.time = inf;
  EXPECT_NE(refusal(encode_checkpoint(c)).find("time"), std::string::npos);
  c = example();
  c.next_frame = inf;  // a run without trajectory frames: allowed
  EXPECT_EQ(refusal(encode_checkpoint(c)), "(accepted)");
}

TEST(CheckpointFile, AFailedWriteKeepsThePreviousCheckpoint) {
  const fs::path dir = test::fresh_dir("checkpoint_write");
  const fs::path path = dir / "checkpoint.bin";
  Checkpoint first = example();
  write_checkpoint_file(path, first);
  Checkpoint second = example();
  second.next_output = 99;
  write_checkpoint_file(path, second);
  EXPECT_EQ(read_checkpoint_file(path).next_output, 99);
  EXPECT_EQ(read_checkpoint_file(path.string() + ".previous").next_output, 21);

  // A full disk while writing the next one (the temporary file goes to /dev/full).
  fs::create_symlink("/dev/full", path.string() + ".partial");
  Checkpoint third = example();
  third.next_output = 500;
  try {
    write_checkpoint_file(path, third);
    FAIL() << "a write to a full disk succeeded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("disk is full"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("previous checkpoint"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_checkpoint_file(path).next_output, 99);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace thicken
