#pragma once
// TOML in and out around toml++ 3.3 (Debian 12), whose parser and formatter have undefined
// behaviour on some inputs, found by fuzzing (docs/reliability.md): parse_toml refuses the
// characters its whitespace test mishandles before parsing; toml_text and write_toml print
// values without its formatter, whose array layout code is undefined for some numbers.
#include <iosfwd>
#include <string>
#include <string_view>

#include <toml++/toml.h>

namespace thicken {

// toml::parse, after refusing, as a toml::parse_error at its line and column, any character
// outside comments for which toml++ 3.3's whitespace test is undefined: U+00A1..U+0499,
// U+2C5E..U+3057 (but U+3000) and U+FB26..U+FEFE.
toml::table parse_toml(std::string_view text, std::string_view origin);

// A value as TOML text, inline: arrays as [a, b], tables as { k = v }; floats stay floats.
std::string toml_text(const toml::node& node);

// A document: the root's key = value lines, then each sub-table under its [header].
void write_toml(std::ostream& out, const toml::table& table);

}  // namespace thicken
