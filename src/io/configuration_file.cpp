#include "thicken/io/configuration_file.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "thicken/core/error.hpp"
#include "thicken/io/bounded_read.hpp"
#include "thicken/io/number_text.hpp"

namespace thicken {
namespace {

// Value of key=value (or key="value") in an extended XYZ comment line.
std::optional<std::string> comment_value(const std::string& line, const std::string& key) {
  const std::string tag = key + "=";
  std::size_t pos = 0;
  while ((pos = line.find(tag, pos)) != std::string::npos) {
    if (pos == 0 || line[pos - 1] == ' ') break;
    pos += tag.size();
  }
  if (pos == std::string::npos) return std::nullopt;
  pos += tag.size();
  if (pos < line.size() && line[pos] == '"') {
    const auto close = line.find('"', pos + 1);
    if (close == std::string::npos) return std::nullopt;
    return line.substr(pos + 1, close - pos - 1);
  }
  return line.substr(pos, line.find(' ', pos) - pos);
}

}  // namespace

void write_xyz_frame(std::ostream& out, const Configuration& c) {
  const std::string L = exact_text(c.box.edge());
  out << c.particles.size() << '\n'
      << "Lattice=\"" << L << " 0 0 0 " << L << " 0 0 0 " << L << "\""
      << " Properties=species:I:1:pos:R:3:radius:R:1 strain=" << exact_text(c.strain)
      << " time=" << exact_text(c.time) << '\n';
  for (std::size_t i = 0; i < c.particles.size(); ++i) {
    const Vec3& r = c.particles.position[i];
    out << species_label(c.particles.species[i]) << ' ' << exact_text(r.x()) << ' '
        << exact_text(r.y()) << ' ' << exact_text(r.z()) << ' ' << exact_text(c.particles.radius[i])
        << '\n';
  }
}

void write_configuration_file(const std::filesystem::path& path, const Configuration& c) {
  // Written aside and renamed, so an existing file is never left half-written.
  const auto tmp = std::filesystem::path(path.string() + ".tmp");
  {
    std::ofstream out(tmp);
    if (!out) throw Error("cannot open " + tmp.string() + " for writing");
    write_xyz_frame(out, c);
    out.flush();
    if (!out) throw Error("writing " + tmp.string() + " failed (disk full?)");
  }
  std::filesystem::rename(tmp, path);
}

Configuration read_configuration_file(const std::filesystem::path& path) {
  const BoundedText file = read_bounded(path, kConfigurationFileLimit);
  if (file.refusal == "it is a directory")
    throw InputError("particles.file", "\"" + path.string() + "\"",
                     "a configuration file (this is a directory)");
  if (!file.refusal.empty())
    throw InputError("particles.file", "\"" + path.string() + "\"",
                     "a readable configuration file (" + file.refusal + ")");
  return parse_configuration(file.text, path.string());
}

Configuration parse_configuration(std::string_view text, std::string_view origin) {
  const std::string where = std::string(origin) + ":";
  auto fail = [&](std::size_t line, const std::string& what) -> InputError {
    return InputError(where + std::to_string(line) + ": " + what);
  };
  std::vector<std::string> lines;
  std::istringstream in{std::string(text)};
  for (std::string s; std::getline(in, s);) {
    if (!s.empty() && s.back() == '\r') s.pop_back();  // a file saved with CRLF line ends
    lines.push_back(s);
  }

  // Find the last frame: frames are "N", comment, N lines.
  std::size_t start = 0, frame = std::string::npos, frame_count = 0;
  while (start < lines.size()) {
    if (lines[start].find_first_not_of(" \t\r") == std::string::npos) {
      ++start;
      continue;
    }
    std::size_t n = 0;
    const auto& s = lines[start];
    auto [p, ec] = std::from_chars(s.data() + s.find_first_not_of(' '), s.data() + s.size(), n);
    if (ec != std::errc() || n == 0)
      throw fail(start + 1, "expected the particle count, found \"" + s + "\"");
    // Compared without start + 2 + n, which a huge count would wrap around.
    if (lines.size() - start < 2 || n > lines.size() - start - 2)
      throw fail(lines.size(), "file ends inside a frame of " + std::to_string(n) + " particles");
    frame = start;
    frame_count = n;
    start += 2 + n;
  }
  if (frame == std::string::npos) throw fail(1, "no frame found");

  const std::size_t n = frame_count;
  const std::string& comment = lines[frame + 1];
  const auto lattice = comment_value(comment, "Lattice");
  if (!lattice) throw fail(frame + 2, "missing Lattice=\"L 0 0 0 L 0 0 0 L\"");
  std::istringstream ls(*lattice);
  std::vector<double> h;
  for (double v; ls >> v;) h.push_back(v);
  if (h.size() != 9 || h[0] <= 0.0 || h[0] != h[4] || h[0] != h[8] || h[1] != 0 || h[2] != 0 ||
      h[3] != 0 || h[5] != 0 || h[6] != 0 || h[7] != 0)
    throw fail(frame + 2,
               "Lattice must be a cube \"L 0 0 0 L 0 0 0 L\", found \"" + *lattice + "\"");
  const auto props = comment_value(comment, "Properties");
  if (!props || *props != "species:I:1:pos:R:3:radius:R:1")
    throw fail(frame + 2, "Properties must be species:I:1:pos:R:3:radius:R:1");

  Configuration c{Particles{}, LeesEdwardsBox(h[0]), 0.0, 0.0};
  // strain= and time= are optional; when given they must be finite numbers.
  for (auto [key, value] : {std::pair{"strain", &c.strain}, std::pair{"time", &c.time}}) {
    const auto written = comment_value(comment, key);
    if (!written) continue;
    const auto [end, ec] =
        std::from_chars(written->data(), written->data() + written->size(), *value);
    if (ec != std::errc() || end != written->data() + written->size() || !std::isfinite(*value))
      throw fail(frame + 2, std::string(key) + "=" + *written + " is not allowed: a finite number");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t ln = frame + 2 + i;
    std::istringstream row(lines[ln]);
    int species = 0;
    double x, y, z, a;
    if (!(row >> species >> x >> y >> z >> a))
      throw fail(ln + 1, "expected \"species x y z radius\", found \"" + lines[ln] + "\"");
    if (species < 1 || species > kMostSizeClasses)
      throw fail(ln + 1, "species " + std::to_string(species) +
                             " is not allowed: 1 (large) or 2 (small), or a size class 1 to " +
                             std::to_string(kMostSizeClasses));
    if (!(a > 0.0) || !std::isfinite(a))
      throw fail(ln + 1, "radius " + exact_text(a) + " is not allowed: a finite number > 0");
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
      throw fail(ln + 1, "positions must be finite numbers");
    c.particles.add(Vec3(x, y, z), a, static_cast<Species>(species));
  }
  return c;
}

}  // namespace thicken
