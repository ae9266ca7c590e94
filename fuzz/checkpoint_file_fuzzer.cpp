// decode_checkpoint on arbitrary bytes: a Checkpoint or an InputError naming the file, never a
// crash. Random bytes almost never pass the header and its checksum, so an input that starts
// with 'B' is taken as the CBOR body and given a valid header first: then the field checks behind
// the checksum are what is fuzzed. Whatever is accepted must encode and decode again.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_support.hpp"
#include "thicken/io/checkpoint_file.hpp"

namespace {

std::string with_valid_header(std::string_view body) {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a 64, as the checkpoint header has it
  for (const char c : body) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return "thicken checkpoint\nformat 1\nbytes " + std::to_string(body.size()) + "\nfnv1a64 " + hex +
         "\n" + std::string(body);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string origin = "fuzz_checkpoint.bin";
  std::string_view input = thicken::fuzz::as_text(data, size);
  std::string bytes(input);
  if (!input.empty() && input[0] == 'B') bytes = with_valid_header(input.substr(1));
  thicken::Checkpoint c;
  try {
    c = thicken::decode_checkpoint(bytes, origin);
  } catch (const thicken::InputError& e) {
    thicken::fuzz::expect_names(e, origin);
    return 0;
  }
  const thicken::Checkpoint again =
      thicken::decode_checkpoint(thicken::encode_checkpoint(c), origin);
  if (again.dynamics.coordinates != c.dynamics.coordinates || again.next_output != c.next_output) {
    std::fprintf(stderr, "an accepted checkpoint does not survive encode and decode\n");
    std::abort();
  }
  return 0;
}
