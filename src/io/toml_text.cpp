#include "toml_text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <ostream>
#include <sstream>
#include <utility>

#include "thicken/io/number_text.hpp"

namespace thicken {
namespace {

// toml++ 3.3's is_non_ascii_horizontal_whitespace() reaches TOML_UNREACHABLE for these (the
// generated lookup covers only two of the blocks it does not rule out).
bool undefined_in_toml_whitespace_test(char32_t c) {
  if (c < 0xA0 || c > 0xFEFF) return false;
  const std::uint32_t block = (static_cast<std::uint32_t>(c) - 0xA0u) / 0x3FAu;
  if ((std::uint64_t{1} << block) & 0x7FFFFFFFFFFFF75Eull) return false;
  if (c == 0xA0 || c == 0x3000 || c == 0xFEFF) return false;
  return block != 5 && block != 7;
}

// The code point starting at text[i] and its length in bytes; a malformed sequence reads as one
// byte (toml++ reports it).
std::pair<char32_t, std::size_t> code_point(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  const std::size_t length = lead < 0x80         ? 1
                             : lead >> 5 == 0x6  ? 2
                             : lead >> 4 == 0xE  ? 3
                             : lead >> 3 == 0x1E ? 4
                                                 : 0;
  if (length <= 1 || i + length > text.size()) return {lead, 1};
  char32_t c = lead & (0x7Fu >> length);
  for (std::size_t k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xC0u) != 0x80u) return {lead, 1};
    c = (c << 6) | (byte(i + k) & 0x3Fu);
  }
  return {c, length};
}

// Refuses the characters above anywhere but in comments (toml++ tests some characters of keys and
// strings as whitespace too). Strings are tracked only to tell a '#' that starts a comment from
// one inside a string.
void check_characters(std::string_view text, std::string_view origin) {
  enum class In { code, comment, basic, literal, multiline_basic, multiline_literal };
  In in = In::code;
  bool escaped = false;  // the previous character was a backslash in a basic string
  std::uint32_t line = 1, column = 1;
  const auto at = [&](std::size_t i, std::string_view s) { return text.substr(i, s.size()) == s; };
  for (std::size_t i = 0; i < text.size();) {
    const auto [c, length] = code_point(text, i);
    if (in != In::comment && undefined_in_toml_whitespace_test(c)) {
      char name[16];
      std::snprintf(name, sizeof name, "U+%04X", static_cast<unsigned>(c));
      const std::string what = std::string("the character ") + name +
                               " is not supported outside comments (toml++ 3.3 mishandles "
                               "U+00A1..U+0499, U+2C5E..U+3057 and U+FB26..U+FEFE)";
      throw toml::parse_error(what.c_str(), toml::source_position{line, column},
                              std::make_shared<const std::string>(origin));
    }
    std::size_t step = length;
    if (c == '\n') {
      if (in != In::multiline_basic && in != In::multiline_literal) in = In::code;
      escaped = false;
      ++line;
      column = 1;
      i += step;
      continue;
    }
    const bool was_escaped = escaped;
    escaped = false;
    switch (in) {
      case In::code:
        if (c == '#')
          in = In::comment;
        else if (at(i, "\"\"\""))
          in = In::multiline_basic, step = 3;
        else if (at(i, "'''"))
          in = In::multiline_literal, step = 3;
        else if (c == '"')
          in = In::basic;
        else if (c == '\'')
          in = In::literal;
        break;
      case In::basic:
      case In::multiline_basic:
        if (was_escaped) break;
        if (c == '\\')
          escaped = true;
        else if (in == In::basic && c == '"')
          in = In::code;
        else if (in == In::multiline_basic && at(i, "\"\"\""))
          in = In::code, step = 3;
        break;
      case In::literal:
        if (c == '\'') in = In::code;
        break;
      case In::multiline_literal:
        if (at(i, "'''")) in = In::code, step = 3;
        break;
      case In::comment:
        break;
    }
    column += step == 3 ? 3 : 1;
    i += step;
  }
}

std::string quoted(std::string_view s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (u < 0x20 || u == 0x7F) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04X", static_cast<unsigned>(u));
      out += escaped;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

std::string key_text(std::string_view key) {
  const bool bare = !key.empty() && key.find_first_not_of(
                                        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                        "0123456789_-") == std::string_view::npos;
  return bare ? std::string(key) : quoted(key);
}

std::string float_text(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  std::string s = exact_text(x);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";  // 2.0, not the integer 2
  return s;
}

void write_table(std::ostream& out, const toml::table& table, const std::string& path) {
  bool has_values = false;
  for (const auto& [key, node] : table) {
    if (node.is_table()) continue;
    out << key_text(key.str()) << " = " << toml_text(node) << '\n';
    has_values = true;
  }
  for (const auto& [key, node] : table) {
    const toml::table* sub = node.as_table();
    if (sub == nullptr) continue;
    const std::string sub_path =
        path.empty() ? key_text(key.str()) : path + "." + key_text(key.str());
    // A table holding only tables needs no header of its own; an empty one does (it exists).
    const bool header = sub->empty() || std::any_of(sub->begin(), sub->end(), [](const auto& kv) {
                          return !kv.second.is_table();
                        });
    if (header) out << (has_values || !path.empty() ? "\n[" : "[") << sub_path << "]\n";
    has_values = has_values || header;
    write_table(out, *sub, sub_path);
  }
}

}  // namespace

toml::table parse_toml(std::string_view text, std::string_view origin) {
  check_characters(text, origin);
  return toml::parse(text, origin);
}

std::string toml_text(const toml::node& node) {
  if (const auto* s = node.as_string()) return quoted(s->get());
  if (const auto* i = node.as_integer()) return std::to_string(i->get());
  if (const auto* f = node.as_floating_point()) return float_text(f->get());
  if (const auto* b = node.as_boolean()) return b->get() ? "true" : "false";
  if (const auto* a = node.as_array()) {
    std::string out = "[";
    for (std::size_t k = 0; k < a->size(); ++k) out += (k ? ", " : "") + toml_text(*a->get(k));
    return out + "]";
  }
  if (const auto* t = node.as_table()) {
    std::string out;
    for (const auto& [key, value] : *t)
      out += (out.empty() ? "{ " : ", ") + key_text(key.str()) + " = " + toml_text(value);
    return out.empty() ? "{}" : out + " }";
  }
  // Dates and times: toml++ prints a single one without the array layout code.
  std::ostringstream out;
  node.visit([&out](const auto& value) { out << value; });
  return out.str();
}

void write_toml(std::ostream& out, const toml::table& table) {
  write_table(out, table, "");
}

}  // namespace thicken
