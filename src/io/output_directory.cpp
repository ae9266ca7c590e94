#include "thicken/io/output_directory.hpp"

#include <fstream>
#include <system_error>

#include "thicken/core/error.hpp"

namespace thicken {

void prepare_output_directory(const std::filesystem::path& dir, bool force) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec))
      throw InputError("--out", "\"" + dir.string() + "\"", "a directory (this path is a file)");
    if (!fs::is_empty(dir, ec) && !force)
      throw InputError("--out", "\"" + dir.string() + "\"",
                       "a new or empty directory; it holds earlier results (use --force to "
                       "overwrite them, or choose another --out)");
  } else if (!fs::create_directories(dir, ec) || ec) {
    throw Error("cannot create output directory " + dir.string() + ": " + ec.message());
  }
  // Fail now, not after hours of work, if the directory is not writable.
  const auto probe = dir / ".write-test";
  {
    std::ofstream out(probe);
    if (!out) throw Error("output directory " + dir.string() + " is not writable");
  }
  fs::remove(probe, ec);
}

}  // namespace thicken
