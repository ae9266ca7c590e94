#include "thicken/io/contact_file.hpp"

#include <charconv>
#include <fstream>
#include <string>

#include "thicken/core/error.hpp"
#include "thicken/scene/particles.hpp"

namespace thicken {
namespace {

std::string exact(double v) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, end);
}

}  // namespace

void write_contact_file(const std::filesystem::path& path, double strain,
                        std::span<const ContactRecord> contacts) {
  std::ofstream out(path);
  if (!out) throw Error("cannot open " + path.string() + " for writing");
  out << "strain,i,j,type,gap,normal_force,tangential_force,tangential_x,tangential_y,"
         "tangential_z,state\n";
  for (const ContactRecord& c : contacts) {
    out << exact(strain) << ',' << c.i << ',' << c.j << ',' << contact_type_name(c.type) << ','
        << exact(c.gap) << ',' << exact(c.normal_force) << ',' << exact(c.tangential_force.norm())
        << ',' << exact(c.tangential_force.x()) << ',' << exact(c.tangential_force.y()) << ','
        << exact(c.tangential_force.z()) << ',' << friction_state_name(c.state) << '\n';
  }
  out.flush();
  if (!out) throw Error("writing " + path.string() + " failed (disk full?)");
}

}  // namespace thicken
