#pragma once
// Per-contact snapshots (contacts_<k>.csv): one row per pair in contact, for analysis scripts.
// Columns: strain, i, j, type (11, 12, 22), gap, normal_force, tangential_force (magnitude),
// tangential_x, tangential_y, tangential_z (force on i), state (frictionless, sticking, sliding).
#include <filesystem>
#include <span>

#include "thicken/dynamics/observation.hpp"

namespace thicken {

void write_contact_file(const std::filesystem::path& path, double strain,
                        std::span<const ContactRecord> contacts);

}  // namespace thicken
