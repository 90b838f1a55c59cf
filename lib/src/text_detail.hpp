#pragma once
// Private helpers for error messages.
#include <sstream>
#include <string>

namespace flextrack::detail {

/// A double with all its digits, for messages that quote the value found.
inline std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

}  // namespace flextrack::detail
