// The strict JSON walker of the scene reader (json_value.hpp).

#include "common/json_value.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/suggest.hpp"
#include "common/text_detail.hpp"
#include "flextrack/common/errors.hpp"

namespace flextrack {

namespace detail {

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + ("\"" + v[i] + "\"");
  return out;
}

std::string childPath(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

}  // namespace

std::string describeJson(const nlohmann::json& j) {
  const std::string s = j.dump();
  // A string (a file path) keeps its last path component: the file name identifies it
  // wherever the tree lives. Arrays and objects keep their head.
  if (j.is_string()) return shortenForMessage(s, 60);
  return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

void JsonValue::fail(const std::string& expected) const {
  throw InputError(*file_, path_, "found " + describeJson(*j_) + ", expected " + expected);
}

void JsonValue::failMessage(const std::string& message) const {
  throw InputError(*file_, path_, message);
}

const JsonValue& JsonValue::requireKeys(const std::vector<std::string>& allowed) const {
  if (!j_->is_object()) fail("an object");
  for (auto it = j_->begin(); it != j_->end(); ++it) {
    if (std::find(allowed.begin(), allowed.end(), it.key()) != allowed.end()) continue;
    const std::string near = nearestKey(it.key(), allowed);
    throw InputError(*file_, childPath(path_, it.key()),
                     "unknown key \"" + it.key() + "\"" +
                         (near.empty() ? "" : " (did you mean \"" + near + "\"?)") +
                         "; valid keys here: " + join(allowed));
  }
  return *this;
}

bool JsonValue::has(const std::string& key) const {
  return j_->is_object() && j_->contains(key);
}

JsonValue JsonValue::at(const std::string& key, const std::string& what) const {
  if (!j_->is_object()) fail("an object");
  auto it = j_->find(key);
  if (it == j_->end())
    throw InputError(*file_, childPath(path_, key),
                     "missing required key" + (what.empty() ? "" : " (expected " + what + ")"));
  return JsonValue(*it, childPath(path_, key), *file_);
}

std::optional<JsonValue> JsonValue::find(const std::string& key) const {
  if (!j_->is_object()) fail("an object");
  auto it = j_->find(key);
  if (it == j_->end()) return std::nullopt;
  return JsonValue(*it, childPath(path_, key), *file_);
}

std::string JsonValue::exactlyOne(const std::vector<std::string>& keys) const {
  const std::string k = atMostOne(keys);
  if (k.empty()) failMessage("expected exactly one of the keys " + join(keys) + ", found none");
  return k;
}

std::string JsonValue::atMostOne(const std::vector<std::string>& keys) const {
  std::vector<std::string> present;
  for (const std::string& k : keys)
    if (has(k)) present.push_back(k);
  if (present.size() > 1)
    failMessage("found the keys " + join(present) + ", expected only one of them");
  return present.empty() ? std::string() : present[0];
}

double JsonValue::number() const {
  if (!j_->is_number()) fail("a number");
  const double x = j_->get<double>();
  if (!std::isfinite(x)) fail("a finite number");
  return x;
}

double JsonValue::positive() const {
  const double x = number();
  if (!(x > 0)) fail("a number > 0");
  return x;
}

double JsonValue::nonNegative() const {
  const double x = number();
  if (!(x >= 0)) fail("a number >= 0");
  return x;
}

double JsonValue::inRange(double lo, double hi, bool lo_open, bool hi_open) const {
  const double x = number();
  const bool ok = (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  if (!ok) {
    std::ostringstream os;
    os << "a number in " << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
    fail(os.str());
  }
  return x;
}

int JsonValue::integer() const {
  if (!j_->is_number()) fail("an integer");
  const double x = j_->get<double>();
  if (!std::isfinite(x) || std::floor(x) != x || std::abs(x) > 1e9) fail("an integer");
  return static_cast<int>(x);
}

int JsonValue::integerAtLeast(int lo) const {
  const int k = integer();
  if (k < lo) fail("an integer >= " + std::to_string(lo));
  return k;
}

int JsonValue::index(int size, const std::string& what) const {
  const int k = integer();
  if (k < 0 || k >= size)
    fail(what + " index in [0, " + std::to_string(size) + ")" +
         (size == 0 ? " (there are none)" : ""));
  return k;
}

bool JsonValue::boolean() const {
  if (!j_->is_boolean()) fail("true or false");
  return j_->get<bool>();
}

std::string JsonValue::string() const {
  if (!j_->is_string()) fail("a string");
  return j_->get<std::string>();
}

std::string JsonValue::choice(const std::vector<std::string>& options) const {
  if (!j_->is_string()) fail("one of " + join(options));
  const std::string s = j_->get<std::string>();
  if (std::find(options.begin(), options.end(), s) != options.end()) return s;
  const std::string near = nearestKey(s, options);
  fail("one of " + join(options) + (near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
}

std::vector<JsonValue> JsonValue::array(std::size_t min_size) const {
  if (!j_->is_array()) fail("an array");
  if (j_->size() < min_size)
    fail("an array of at least " + std::to_string(min_size) + " entries");
  std::vector<JsonValue> out;
  out.reserve(j_->size());
  for (std::size_t i = 0; i < j_->size(); ++i)
    out.emplace_back((*j_)[i], path_ + "[" + std::to_string(i) + "]", *file_);
  return out;
}

Eigen::Vector3d JsonValue::vector3(bool allow_2) const {
  if (!j_->is_array() || !(j_->size() == 3 || (allow_2 && j_->size() == 2)))
    fail(allow_2 ? "an array [x, y] or [x, y, z]" : "an array [x, y, z]");
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  const std::vector<JsonValue> items = array();
  for (std::size_t i = 0; i < items.size(); ++i) v(static_cast<int>(i)) = items[i].number();
  return v;
}

Eigen::VectorXd JsonValue::numbers(std::size_t min_size) const {
  const std::vector<JsonValue> items = array(min_size);
  Eigen::VectorXd v(static_cast<int>(items.size()));
  for (std::size_t i = 0; i < items.size(); ++i) v(static_cast<int>(i)) = items[i].number();
  return v;
}

double JsonValue::number(const std::string& key, double fallback) const {
  const auto v = find(key);
  return v ? v->number() : fallback;
}

bool JsonValue::boolean(const std::string& key, bool fallback) const {
  const auto v = find(key);
  return v ? v->boolean() : fallback;
}

}  // namespace detail
}  // namespace flextrack
