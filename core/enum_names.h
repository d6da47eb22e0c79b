#pragma once
/// @file
/// Text names of enumerators, for enums written in specs and records.
///
/// An enum E opts in with a function found by argument-dependent lookup that
/// lists every enumerator once, with its name:
///   constexpr std::array<std::pair<E, std::string_view>, N> EnumNames(E);
/// Spec readers and writers (campaigns/spec_json.h) then read and write E as
/// one of those names.

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

namespace ridgeline {

template <class E>
concept NamedEnum = std::is_enum_v<E> && requires(E value) {
  EnumNames(value);
};

/// Name of `value`.
/// @throws std::logic_error when `value` is not an enumerator of E's table.
template <NamedEnum E>
std::string_view EnumName(E value) {
  for (const auto& [candidate, name] : EnumNames(value)) {
    if (candidate == value) return name;
  }
  throw std::logic_error("enumerator without a name");
}

/// The enumerator named `name`; std::nullopt when no enumerator has that name.
template <NamedEnum E>
std::optional<E> ParseEnum(std::string_view name) {
  for (const auto& [value, candidate] : EnumNames(E{})) {
    if (candidate == name) return value;
  }
  return std::nullopt;
}

/// Every name of E in table order, quoted and comma separated: "a", "b", "c".
template <NamedEnum E>
std::string EnumNameList() {
  std::string list;
  for (const auto& [value, name] : EnumNames(E{})) {
    list += (list.empty() ? "\"" : ", \"") + std::string(name) + "\"";
  }
  return list;
}

}  // namespace ridgeline
