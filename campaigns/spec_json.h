#pragma once
/// @file
/// Reading and writing configuration structs as JSON with path-precise errors.
///
/// Configuration structs describe their fields once, in a template member
///   template <class V> void VisitFields(V& v) { v.Required("name", name); v.Optional("x", x); }
/// and JsonFieldReader / JsonFieldWriter walk that list. Reading reports every
/// problem (missing required field, unknown field, wrong type) with the file
/// and the JSON path, e.g. `spec.json: /scenario/vehicle/mass_kg: expected a
/// number, found string "heavy"`.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/enum_names.h"
#include "core/field_error.h"

namespace ridgeline::campaigns {

/// Collects the problems found in one input file.
class SpecDiagnostics {
 public:
  explicit SpecDiagnostics(std::string file) : file_(std::move(file)) {}
  /// Records `message` at JSON path `path` ("" is the document root).
  void Add(const std::string& path, const std::string& message);
  /// Records each validation error under `prefix`.
  void AddAll(const std::string& prefix, const FieldErrors& errors);
  bool empty() const { return messages_.empty(); }
  const std::vector<std::string>& messages() const { return messages_; }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::vector<std::string> messages_;
};

/// Thrown when an input is refused; what() lists every problem, one per line.
class SpecError : public std::runtime_error {
 public:
  explicit SpecError(const std::vector<std::string>& messages);
  const std::vector<std::string>& messages() const { return messages_; }

 private:
  std::vector<std::string> messages_;
};

/// Throws SpecError when `diagnostics` holds any problem.
void ThrowIfAny(const SpecDiagnostics& diagnostics);

/// Short description of a JSON value for error messages: `string "abc"`, `number 3`.
std::string DescribeJson(const nlohmann::json& value);

/// True when `pointer` names a value in `document`. Unlike
/// nlohmann::json::contains, never throws: a token that cannot index an array
/// (empty, signed, with a leading zero) means "not there".
bool ContainsPath(const nlohmann::json& document, const nlohmann::json::json_pointer& pointer);

class JsonFieldReader;

template <class T>
concept Visitable = requires(T& value, JsonFieldReader& reader) {
  value.VisitFields(reader);
};

void ReadJson(const nlohmann::json& node, const std::string& path, SpecDiagnostics* diagnostics, double& value);
void ReadJson(const nlohmann::json& node, const std::string& path, SpecDiagnostics* diagnostics, int& value);
void ReadJson(const nlohmann::json& node, const std::string& path, SpecDiagnostics* diagnostics, std::uint64_t& value);
void ReadJson(const nlohmann::json& node, const std::string& path, SpecDiagnostics* diagnostics, bool& value);
void ReadJson(const nlohmann::json& node, const std::string& path, SpecDiagnostics* diagnostics, std::string& value);
void ReadJson(const nlohmann::json& node, const std::string& path, SpecDiagnostics* diagnostics,
              Eigen::Vector2d& value);
void ReadJson(const nlohmann::json& node, const std::string& path, SpecDiagnostics* diagnostics,
              Eigen::Vector3d& value);
template <NamedEnum E>
void ReadJson(const nlohmann::json& node, const std::string& path, SpecDiagnostics* diagnostics, E& value);
template <std::size_t N>
void ReadJson(const nlohmann::json& node, const std::string& path, SpecDiagnostics* diagnostics,
              std::array<double, N>& value);
template <class T>
void ReadJson(const nlohmann::json& node, const std::string& path, SpecDiagnostics* diagnostics, std::vector<T>& value);
template <Visitable T>
void ReadJson(const nlohmann::json& node, const std::string& path, SpecDiagnostics* diagnostics, T& value);

/// Visitor that fills a struct from a JSON object.
class JsonFieldReader {
 public:
  JsonFieldReader(const nlohmann::json& object, std::string path, SpecDiagnostics* diagnostics)
      : object_(object), path_(std::move(path)), diagnostics_(diagnostics) {}

  template <class T>
  void Required(const char* key, T& value) {
    Field(key, value, true);
  }
  template <class T>
  void Optional(const char* key, T& value) {
    Field(key, value, false);
  }
  /// Read as Optional; the writer leaves the key out while it holds `default_value`.
  template <class T>
  void OptionalOmittedAtDefault(const char* key, T& value, const T& /*default_value*/) {
    Field(key, value, false);
  }

  /// Reports every key of the object that no Required/Optional call named.
  void ReportUnknownKeys();

 private:
  template <class T>
  void Field(const char* key, T& value, bool required) {
    known_.insert(key);
    const auto found = object_.find(key);
    if (found == object_.end()) {
      if (required) diagnostics_->Add(path_ + "/" + key, "missing required field");
      return;
    }
    ReadJson(*found, path_ + "/" + key, diagnostics_, value);
  }

  const nlohmann::json& object_;
  std::string path_;
  SpecDiagnostics* diagnostics_;
  std::set<std::string> known_;
};

/// An enum is one of its names (core/enum_names.h).
template <NamedEnum E>
void ReadJson(const nlohmann::json& node, const std::string& path, SpecDiagnostics* diagnostics, E& value) {
  const std::optional<E> parsed = node.is_string() ? ParseEnum<E>(node.get<std::string>()) : std::optional<E>();
  if (!parsed) {
    diagnostics->Add(path, "expected one of " + EnumNameList<E>() + ", found " + DescribeJson(node));
    return;
  }
  value = *parsed;
}

template <std::size_t N>
void ReadJson(const nlohmann::json& node, const std::string& path, SpecDiagnostics* diagnostics,
              std::array<double, N>& value) {
  if (!node.is_array() || node.size() != N) {
    diagnostics->Add(path, "expected an array of " + std::to_string(N) + " numbers, found " + DescribeJson(node));
    return;
  }
  for (std::size_t i = 0; i < N; ++i) ReadJson(node[i], path + "/" + std::to_string(i), diagnostics, value[i]);
}

template <class T>
void ReadJson(const nlohmann::json& node, const std::string& path, SpecDiagnostics* diagnostics,
              std::vector<T>& value) {
  if (!node.is_array()) {
    diagnostics->Add(path, "expected an array, found " + DescribeJson(node));
    return;
  }
  value.assign(node.size(), T{});
  for (std::size_t i = 0; i < node.size(); ++i) {
    ReadJson(node[i], path + "/" + std::to_string(i), diagnostics, value[i]);
  }
}

template <Visitable T>
void ReadJson(const nlohmann::json& node, const std::string& path, SpecDiagnostics* diagnostics, T& value) {
  if (!node.is_object()) {
    diagnostics->Add(path, "expected an object, found " + DescribeJson(node));
    return;
  }
  JsonFieldReader reader(node, path, diagnostics);
  value.VisitFields(reader);
  reader.ReportUnknownKeys();
}

nlohmann::json ToJson(double value);
nlohmann::json ToJson(int value);
nlohmann::json ToJson(std::uint64_t value);
nlohmann::json ToJson(bool value);
nlohmann::json ToJson(const std::string& value);
nlohmann::json ToJson(const Eigen::Vector2d& value);
nlohmann::json ToJson(const Eigen::Vector3d& value);
template <NamedEnum E>
nlohmann::json ToJson(E value) {
  return std::string(EnumName(value));
}
template <std::size_t N>
nlohmann::json ToJson(const std::array<double, N>& value) {
  return nlohmann::json(value);
}
template <class T>
nlohmann::json ToJson(const std::vector<T>& value);
template <Visitable T>
nlohmann::json ToJson(const T& value);

namespace detail {
/// Set while ToJsonWithDefaults writes: fields omitted at their default are written too.
inline thread_local bool write_omitted_defaults = false;
}  // namespace detail

/// Visitor that writes a struct's fields into a JSON object.
class JsonFieldWriter {
 public:
  explicit JsonFieldWriter(nlohmann::json* object) : object_(object) {}
  template <class T>
  void Required(const char* key, T& value) {
    (*object_)[key] = ToJson(value);
  }
  template <class T>
  void Optional(const char* key, T& value) {
    (*object_)[key] = ToJson(value);
  }
  /// Written only when it differs from `default_value`, so a field added with
  /// today's behaviour as its default leaves existing resolved specs (records,
  /// spec hashes) byte-identical.
  template <class T>
  void OptionalOmittedAtDefault(const char* key, T& value, const T& default_value) {
    if (detail::write_omitted_defaults || !(value == default_value)) (*object_)[key] = ToJson(value);
  }

 private:
  nlohmann::json* object_;
};

template <class T>
nlohmann::json ToJson(const std::vector<T>& value) {
  nlohmann::json array = nlohmann::json::array();
  for (const T& item : value) array.push_back(ToJson(item));
  return array;
}

template <Visitable T>
nlohmann::json ToJson(const T& value) {
  nlohmann::json object = nlohmann::json::object();
  T copy = value;  // VisitFields takes a mutable reference; the writer only reads.
  JsonFieldWriter writer(&object);
  copy.VisitFields(writer);
  return object;
}

/// ToJson with every field, those omitted at their defaults included: the
/// tree a dotted scenario path (a variant override, a dispersion) is looked up in.
template <Visitable T>
nlohmann::json ToJsonWithDefaults(const T& value) {
  struct Restore {
    bool previous = detail::write_omitted_defaults;
    ~Restore() { detail::write_omitted_defaults = previous; }
  } restore;
  detail::write_omitted_defaults = true;
  return ToJson(value);
}

}  // namespace ridgeline::campaigns
