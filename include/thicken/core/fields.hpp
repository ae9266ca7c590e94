#pragma once
// Named fields of a statistics struct, declared once per struct by an overload of
// `fields(std::type_identity<S>)`: the struct's sum, its JSON (summary.json) and its checkpoint
// record all follow from that one list, so a new counter is added in one place.
#include <tuple>
#include <type_traits>

namespace thicken {

template <class S, class T>
struct Field {
  const char* name;  // the key in summary.json and in checkpoints
  T S::*member;
};
// Spelled out for compilers without class template argument deduction for aggregates (clang 14).
template <class S, class T>
Field(const char*, T S::*) -> Field<S, T>;

// Calls f(field) for every field of S, in declaration order.
template <class S, class F>
constexpr void for_each_field(F&& f) {
  std::apply([&](const auto&... field) { (f(field), ...); }, fields(std::type_identity<S>{}));
}

// The field-by-field sum of two records of S (counters and seconds add up).
template <class S>
S sum_of_fields(S a, const S& b) {
  for_each_field<S>([&](const auto& field) { a.*field.member += b.*field.member; });
  return a;
}

}  // namespace thicken
