#pragma once
/// @file
/// Error type for bad input files (Matrix Market matrices, meshes, scenes).

#include <stdexcept>
#include <string>

namespace flextrack {

/// Bad content in an input file. what() reads "file:location: message", where location is a
/// line ("line 12") or a JSON path ("dofs[3][2]"); the message names the value found and what
/// was expected.
class InputError : public std::runtime_error {
 public:
  /// @param file path of the offending file
  /// @param location "line N" or a JSON path; may be empty for whole-file problems
  /// @param message what was found and what was expected
  InputError(std::string file, std::string location, const std::string& message)
      : std::runtime_error(file + (location.empty() ? "" : ":" + location) + ": " + message),
        file_(std::move(file)),
        location_(std::move(location)) {}

  /// Path of the offending file.
  const std::string& file() const { return file_; }
  /// Line ("line 12") or JSON path ("dofs[3][2]") of the offending entry.
  const std::string& location() const { return location_; }

 private:
  std::string file_;
  std::string location_;
};

}  // namespace flextrack
