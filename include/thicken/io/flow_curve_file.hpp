#pragma once
// flowcurve.csv: one row per run of a sweep, its steady-state means and standard errors (M9).
// Columns: run, control ("stress" or "rate"), control_value, xi, phi, seed, then for each
// observable X in sigma (sigma_xz / sigma0), eta_r, f, f_11, f_12, f_22 (and f_13, ... with more
// size classes), Z, N1, N2, pressure, shear_rate and the by-type columns, the pair X, X_sem; then
// steady (1 if eta_r and f passed the steady-state check, else
// 0) and wall_seconds. Empty cells are quantities a run did not measure.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "thicken/io/run_summary.hpp"
#include "thicken/rheology/flow_curve.hpp"

namespace thicken {

struct FlowCurveRow {
  std::string run;
  RunSummary summary;  // the run's summary.json
};

// The observables of the table for a number of contact types (3 for two size classes), in
// column order (each followed by its _sem column).
std::vector<std::string> flow_curve_observables(int contact_types);
// The contact types a run's summary has (from its Z_ij means; at least the paper's 3).
int contact_types_of(const RunSummary& summary);

// Writes the table (to a temporary file, then renamed: a reader never sees half a table).
void write_flow_curve(const std::filesystem::path& path, const std::vector<FlowCurveRow>& rows);

// Reads a flowcurve.csv for analysis. Needs the columns sigma, xi, phi, eta_r and f; the errors
// and f_ij are optional (0 when absent). Malformed input is an InputError naming the file, line
// and column.
std::vector<FlowCurvePoint> read_flow_curve(const std::filesystem::path& path);
// The same from the file's text; path names it in error messages.
std::vector<FlowCurvePoint> parse_flow_curve(std::string_view text,
                                             const std::filesystem::path& path);

// A CSV file as a header and rows of cells, for the readers above and of experimental curves.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;  // the file line of each row
  // Index of a column, -1 if absent.
  int column(const std::string& name) const;
};
CsvTable read_csv(const std::filesystem::path& path);
CsvTable parse_csv(std::string_view text, const std::filesystem::path& path);
// What a cell may hold: a finite number; a finite number or nothing (read as NaN); or any number
// the CSV writer writes, nan and inf included (a timeseries read back).
enum class CsvCell { finite, finite_or_empty, any_number };
// The number in cell (row, column); an InputError naming file, line and column if it is not of
// the kind asked for.
double csv_number(const CsvTable& t, const std::filesystem::path& path, std::size_t row, int column,
                  CsvCell kind = CsvCell::finite);

}  // namespace thicken
