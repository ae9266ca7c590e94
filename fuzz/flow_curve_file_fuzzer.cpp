// The CSV readers on arbitrary text: parse_csv, csv_number on every cell (empty allowed or not)
// and parse_flow_curve give tables, numbers and points or an InputError naming the file.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "thicken/io/flow_curve_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = thicken::fuzz::as_text(data, size);
  const std::filesystem::path path = "fuzz_flowcurve.csv";
  try {
    const thicken::CsvTable t = thicken::parse_csv(text, path);
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      for (std::size_t c = 0; c < t.header.size(); ++c) {
        try {
          (void)thicken::csv_number(t, path, r, static_cast<int>(c),
                                    static_cast<thicken::CsvCell>(c % 3));
        } catch (const thicken::InputError& e) {
          thicken::fuzz::expect_names(e, path.string());
        }
      }
    }
  } catch (const thicken::InputError& e) {
    thicken::fuzz::expect_names(e, path.string());
  }
  try {
    (void)thicken::parse_flow_curve(text, path);
  } catch (const thicken::InputError& e) {
    thicken::fuzz::expect_names(e, path.string());
  }
  return 0;
}
