#pragma once
// The shortest decimal text of a double that reads back to the same double.
#include <charconv>
#include <string>

namespace flextrack::detail {

/// The shortest form of `x` that reads back to the same double (0.9, not 0.90000000000000002):
/// the numbers of error messages and of the tables a sweep writes.
inline std::string formatDouble(double x) {
  char buffer[32];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, r.ptr);
}

}  // namespace flextrack::detail
