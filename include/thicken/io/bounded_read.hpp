#pragma once
// Reads a whole input file only if it is a regular file within a size limit: a device such as
// /dev/zero, a pipe, or a file far larger than its kind can be is refused before it is read, so
// that no input can hang a run or exhaust its memory.
#include <cstdint>
#include <filesystem>
#include <string>

namespace thicken {

// Size limits per kind of input (bytes).
inline constexpr std::uintmax_t kSceneFileLimit = 1u << 20;            // scenes and sweeps: KBs
inline constexpr std::uintmax_t kTableFileLimit = 256u << 20;          // flow curves, CSVs
inline constexpr std::uintmax_t kSummaryFileLimit = 16u << 20;         // summary.json: KBs
inline constexpr std::uintmax_t kConfigurationFileLimit = 4ull << 30;  // ~1e7 particles
inline constexpr std::uintmax_t kCheckpointFileLimit = 4ull << 30;

struct BoundedText {
  std::string text;
  // Empty if the file was read; else why not, to follow "cannot read <what> <path>: ".
  std::string refusal;
};

BoundedText read_bounded(const std::filesystem::path& path, std::uintmax_t limit);

}  // namespace thicken
