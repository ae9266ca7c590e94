#pragma once
// A CSV table written row by row and flushed after each row, so a crash loses at most one row.
// Plain RFC-4180-ish output that pandas, gnuplot and matplotlib read directly.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace thicken {

class CsvWriter {
 public:
  CsvWriter(const std::filesystem::path& path, std::vector<std::string> columns);
  const std::vector<std::string>& columns() const { return columns_; }
  // values.size() must equal the number of columns. Numbers with 17 significant digits.
  void write_row(const std::vector<double>& values);

 private:
  std::filesystem::path path_;
  std::ofstream out_;
  std::vector<std::string> columns_;
};

}  // namespace thicken
