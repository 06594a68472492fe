#pragma once
// YamlReader: the checks every tubewatch YAML file reader shares (scene files,
// model files): numbers that must be finite, keys that must exist, keys that
// must not be unknown (a typo never passes silently), each failure an
// InputError naming the file, the 1-based line and the field.
// Header-only; include it only from layers that link yaml-cpp.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstddef>
#include <set>
#include <string>

#include "tubewatch/core/bad_input.hpp"
#include "tubewatch/core/error.hpp"

namespace tubewatch {

class YamlReader {
 public:
  explicit YamlReader(std::string source) : source_(std::move(source)) {}

  /// yaml-cpp marks are 0-based; a node not read from text has line -1 (-> 0, unknown).
  static std::size_t line_of(const YAML::Node& n) {
    const YAML::Mark m = n.Mark();
    return m.line >= 0 ? static_cast<std::size_t>(m.line) + 1 : 0;
  }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& field, const std::string& msg) const {
    throw InputError({source_, line_of(at), field}, msg);
  }

  /// map[key], or an error "missing key" reported as `field`.
  YAML::Node get(const YAML::Node& map, const std::string& key, const std::string& field) const {
    const YAML::Node n = map[key];
    if (!n) fail(map, field, "missing key '" + key + "'");
    return n;
  }

  /// A finite double.
  double number(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(n, field, "expected a number");
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, field, "expected a number, got " + quote_text(n.Scalar()));
    }
    if (!std::isfinite(v)) fail(n, field, "not a finite number: " + quote_text(n.Scalar()));
    return v;
  }

  /// Rejects keys of `map` outside `allowed`; the field reported is prefix + key.
  void check_keys(const YAML::Node& map, const std::string& prefix, const std::set<std::string>& allowed) const {
    for (const auto& kv : map) {
      // A complex key (`? [a, b]: 1`, `? {a: 1}: 2`) names no field, and yaml-cpp's
      // as<std::string>() throws its own BadConversion on it, not an InputError
      // (found by fuzz/fuzz_model.cpp).
      if (kv.first.IsSequence() || kv.first.IsMap()) {
        fail(kv.first, prefix + "(key)", "a key must be a name, not a list or a mapping");
      }
      const std::string key = kv.first.as<std::string>();
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, prefix + escape_text(key), "unknown key (expected one of: " + list + ")");
      }
    }
  }

  const std::string& source() const noexcept { return source_; }

 private:
  std::string source_;
};

}  // namespace tubewatch
