// The scratch directories of fresh_dir are removed when the test program ends, unless a test
// failed (then they are kept for a look, and named in the output).
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <mutex>
#include <vector>

#include "support/cli_runner.hpp"

namespace thicken::test {
namespace {

std::mutex registry_mutex;
std::vector<fs::path>& registry() {
  static std::vector<fs::path> dirs;
  return dirs;
}

class RemoveScratchDirectories : public ::testing::Environment {
 public:
  void TearDown() override {
    const bool failed = ::testing::UnitTest::GetInstance()->Failed();
    std::lock_guard lock(registry_mutex);
    for (const auto& d : registry()) {
      std::error_code ignored;
      if (failed && fs::exists(d))
        std::cerr << "kept the scratch directory " << d << " of a failed test\n";
      else
        fs::remove_all(d, ignored);
    }
  }
};

[[maybe_unused]] const auto* const environment =
    ::testing::AddGlobalTestEnvironment(new RemoveScratchDirectories);

}  // namespace

void remove_at_exit(const fs::path& dir) {
  std::lock_guard lock(registry_mutex);
  registry().push_back(dir);
}

}  // namespace thicken::test
