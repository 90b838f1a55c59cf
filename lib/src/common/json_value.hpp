#pragma once
// Private to the library: a strict walker over nlohmann::json that tracks the JSON path, for
// the scene reader (scene.cpp). Every accessor throws InputError naming the file, the path
// and the offending value. Not installed.

#include <nlohmann/json.hpp>

#include <Eigen/Core>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "flextrack/common/errors.hpp"

namespace flextrack::detail {

/// A JSON value with its path ("vehicle.wheels[1].offset") and the file it came from.
class JsonValue {
 public:
  JsonValue(const nlohmann::json& j, std::string path, const std::string& file)
      : j_(&j), path_(std::move(path)), file_(&file) {}

  const nlohmann::json& json() const { return *j_; }
  const std::string& path() const { return path_; }
  const std::string& file() const { return *file_; }

  /// Throw "FILE:PATH: found VALUE, expected WHAT".
  [[noreturn]] void fail(const std::string& expected) const;
  /// Throw "FILE:PATH: MESSAGE".
  [[noreturn]] void failMessage(const std::string& message) const;

  // ---- objects ----
  /// This value must be an object whose keys are all in `allowed` (else the unknown key is
  /// reported with the nearest allowed key as a suggestion).
  const JsonValue& requireKeys(const std::vector<std::string>& allowed) const;
  bool has(const std::string& key) const;
  /// Required member. @throws InputError "missing key" (with `what` as the expectation).
  JsonValue at(const std::string& key, const std::string& what = "") const;
  std::optional<JsonValue> find(const std::string& key) const;
  /// Exactly one of `keys` must be present; returns it.
  std::string exactlyOne(const std::vector<std::string>& keys) const;
  /// At most one of `keys` may be present; returns it or "".
  std::string atMostOne(const std::vector<std::string>& keys) const;

  // ---- scalars ----
  double number() const;            ///< finite number
  double positive() const;          ///< finite, > 0
  double nonNegative() const;       ///< finite, >= 0
  double inRange(double lo, double hi, bool lo_open, bool hi_open) const;
  int integer() const;              ///< integral number fitting an int
  int integerAtLeast(int lo) const;
  int index(int size, const std::string& what) const;  ///< integer in [0, size)
  bool boolean() const;
  std::string string() const;
  /// A string among `options` (else the nearest is suggested).
  std::string choice(const std::vector<std::string>& options) const;

  // ---- arrays ----
  std::vector<JsonValue> array(std::size_t min_size = 0) const;
  Eigen::Vector3d vector3(bool allow_2 = false) const;  ///< [x, y, z] (or [x, y] if allowed)
  Eigen::VectorXd numbers(std::size_t min_size = 0) const;

  // ---- shorthands on members ----
  double number(const std::string& key, double fallback) const;
  double positive(const std::string& key) const { return at(key, "a number > 0").positive(); }
  bool boolean(const std::string& key, bool fallback) const;

 private:
  const nlohmann::json* j_;
  std::string path_;
  const std::string* file_;
};

/// Short text of a JSON value for messages: at most about 60 characters; a string keeps its
/// last path component (shortenForMessage, text_detail.hpp), other values their head.
std::string describeJson(const nlohmann::json& j);

}  // namespace flextrack::detail
