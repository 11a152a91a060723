#pragma once
/// A table of an enum's values with their names, in the order they are
/// listed: the one place a set of choices is written. Parsing, printing and
/// the choices an error message offers are all looked up in it.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tessera {

template <typename E>
struct NamedValue {
  E value;
  std::string_view name;
};

/// The value `name` stands for (exact, case-sensitive), or nullopt.
template <typename E, size_t N>
[[nodiscard]] constexpr std::optional<E> value_named(const NamedValue<E> (&table)[N], std::string_view name) {
  for (const NamedValue<E>& v : table)
    if (v.name == name) return v.value;
  return std::nullopt;
}

/// The name of `value`, or "?" for a value not in the table.
template <typename E, size_t N>
[[nodiscard]] constexpr std::string_view name_of(const NamedValue<E> (&table)[N], E value) {
  for (const NamedValue<E>& v : table)
    if (v.value == value) return v.name;
  return "?";
}

/// `"a", "b" or "c"`: the choices, quoted, as an error message offers them.
[[nodiscard]] inline std::string quoted_choices(const std::vector<std::string_view>& names) {
  std::string s;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) s += i + 1 == names.size() ? " or " : ", ";
    s += '"';
    s += names[i];
    s += '"';
  }
  return s;
}

template <typename E, size_t N>
[[nodiscard]] std::string quoted_choices(const NamedValue<E> (&table)[N]) {
  std::vector<std::string_view> names;
  for (const NamedValue<E>& v : table) names.push_back(v.name);
  return quoted_choices(names);
}

}  // namespace tessera
