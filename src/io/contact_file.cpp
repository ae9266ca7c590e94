#include "thicken/io/contact_file.hpp"

#include <charconv>
#include <fstream>
#include <string>

#include "thicken/core/error.hpp"
#include "thicken/io/number_text.hpp"
#include "thicken/scene/particles.hpp"

namespace thicken {
void write_contact_file(const std::filesystem::path& path, double strain,
                        std::span<const ContactRecord> contacts) {
  std::ofstream out(path);
  if (!out) throw Error("cannot open " + path.string() + " for writing");
  out << "strain,i,j,type,gap,normal_force,tangential_force,tangential_x,tangential_y,"
         "tangential_z,state\n";
  for (const ContactRecord& c : contacts) {
    out << exact_text(strain) << ',' << c.i << ',' << c.j << ',' << contact_type_name(c.type) << ','
        << exact_text(c.gap) << ',' << exact_text(c.normal_force) << ','
        << exact_text(c.tangential_force.norm()) << ',' << exact_text(c.tangential_force.x()) << ','
        << exact_text(c.tangential_force.y()) << ',' << exact_text(c.tangential_force.z()) << ','
        << friction_state_name(c.state) << '\n';
  }
  out.flush();
  if (!out) throw Error("writing " + path.string() + " failed (disk full?)");
}

}  // namespace thicken
