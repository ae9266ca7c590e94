#pragma once
// The rows of timeseries.csv: each observation as (column, value), in the order of the table's
// columns (docs/user-guide.md lists them). The stress parts and the friction columns depend on
// the scene's terms; `stage` is there only for a protocol.
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "thicken/dynamics/observation.hpp"
#include "thicken/integrate/integrator.hpp"

namespace thicken {

// One row as (column, value); stage: the protocol's stage that made the row, if any.
std::vector<std::pair<std::string, double>> timeseries_entries(const Observation& o,
                                                               const IntegratorStatistics& s,
                                                               double wall_seconds,
                                                               std::optional<std::size_t> stage);

// The columns of a new table for observations like o.
std::vector<std::string> timeseries_columns(const Observation& o, std::optional<std::size_t> stage);

// The row for a table's columns: a run resumed from a checkpoint of an older version keeps its
// table's columns (NaN for one this version no longer writes).
std::vector<double> timeseries_row_for(const std::vector<std::string>& columns,
                                       const Observation& o, const IntegratorStatistics& s,
                                       double wall_seconds, std::optional<std::size_t> stage);

}  // namespace thicken
