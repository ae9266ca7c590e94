#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "thicken/core/error.hpp"
#include "thicken/io/configuration_file.hpp"

namespace thicken {
namespace {

namespace fs = std::filesystem;

TEST(ConfigurationFile, RoundTripIsExact) {
  Configuration c{Particles{}, LeesEdwardsBox(12.345678901234567), 0.1 + 0.2, 1.0 / 3.0};
  c.particles.add(Vec3(0.1, 1.0 / 7.0, 11.9999999999), 1.0, Species::small);
  c.particles.add(Vec3(3.0, 4.0, 5.0), 4.0, Species::large);
  c.particles.add(Vec3(6.0, 4.0, 5.0), 0.5, static_cast<Species>(kMostSizeClasses));
  const fs::path p = fs::temp_directory_path() / "thicken_roundtrip.xyz";
  write_configuration_file(p, c);
  const Configuration r = read_configuration_file(p);
  EXPECT_EQ(r.box.edge(), c.box.edge());
  EXPECT_EQ(r.strain, c.strain);
  EXPECT_EQ(r.time, c.time);
  ASSERT_EQ(r.particles.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(r.particles.position[i], c.particles.position[i]);
    EXPECT_EQ(r.particles.radius[i], c.particles.radius[i]);
    EXPECT_EQ(r.particles.species[i], c.particles.species[i]);
  }
  fs::remove(p);
}

TEST(ConfigurationFile, ReadsAFileWithCrlfLineEnds) {
  const fs::path p = fs::temp_directory_path() / "thicken_crlf.xyz";
  std::ofstream(p, std::ios::binary)
      << "2\r\nLattice=\"10 0 0 0 10 0 0 0 10\" Properties=species:I:1:pos:R:3:radius:R:1 "
         "strain=0.5 time=2\r\n1 1 1 1 2\r\n2 5 5 5 1\r\n";
  const Configuration c = read_configuration_file(p);
  EXPECT_EQ(c.strain, 0.5);
  EXPECT_EQ(c.time, 2.0);
  ASSERT_EQ(c.particles.size(), 2u);
  EXPECT_EQ(c.particles.radius[1], 1.0);
  fs::remove(p);
}

TEST(ConfigurationFile, MalformedFilesNameTheLine) {
  const fs::path p = fs::temp_directory_path() / "thicken_bad.xyz";
  auto expect_refused = [&](const std::string& text, const std::string& fragment) {
    std::ofstream(p) << text;
    try {
      read_configuration_file(p);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  const std::string head =
      "2\nLattice=\"10 0 0 0 10 0 0 0 10\" Properties=species:I:1:pos:R:3:radius:R:1 strain=0\n";
  expect_refused(head + "2 1 1 1 1\n", "file ends inside a frame");
  expect_refused(head + "2 1 1 1 1\n5 2 2 2 1\n", "species 5");  // labels 1 to kMostSizeClasses
  expect_refused(head + "2 1 1 1 1\n0 2 2 2 1\n", "species 0");
  expect_refused(head + "2 1 1 1 1\n2 2 2 2 -1\n", "radius -1");
  expect_refused(head + "2 1 1 1 1\n2 2 x 2 1\n", ":4:");
  expect_refused(
      "2\nLattice=\"10 0 0 0 11 0 0 0 10\" Properties=species:I:1:pos:R:3:radius:R:1\n"
      "2 1 1 1 1\n2 2 2 2 1\n",
      "cube");
  expect_refused("abc\n", "particle count");
  fs::remove(p);
}

// Found by fuzz/configuration_file_fuzzer: std::stod threw std::invalid_argument (not an
// InputError) for a strain= or time= that is not a number.
TEST(ConfigurationFile, StrainAndTimeMustBeFiniteNumbers) {
  const std::string rest = "2 1 1 1 1\n";
  for (const std::string key :
       {"strain=:.5", "time=abc", "strain=1e999", "time=nan", "strain=0.5x"}) {
    const std::string text =
        "1\nLattice=\"10 0 0 0 10 0 0 0 10\" Properties=species:I:1:pos:R:3:radius:R:1 " + key +
        "\n" + rest;
    try {
      parse_configuration(text, "bad.xyz");
      ADD_FAILURE() << "accepted: " << key;
    } catch (const InputError& e) {
      EXPECT_NE(
          std::string(e.what()).find("bad.xyz:2: " + key + " is not allowed: a finite number"),
          std::string::npos)
          << e.what();
    }
  }
}

// Found by review while writing the fuzz target: a particle count near SIZE_MAX wrapped
// start + 2 + n around, passed the end-of-file check, and the frame search never advanced.
TEST(ConfigurationFile, HugeParticleCountIsRefusedNotWrappedAround) {
  const std::string text =
      "18446744073709551614\nLattice=\"10 0 0 0 10 0 0 0 10\" "
      "Properties=species:I:1:pos:R:3:radius:R:1\n2 1 1 1 1\n";
  try {
    parse_configuration(text, "huge.xyz");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("huge.xyz:3: file ends inside a frame"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace thicken
