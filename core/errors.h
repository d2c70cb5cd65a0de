#pragma once
// The errors kitchenmap throws for bad input and unwritable output. Expected algorithmic failures
// (no overlap, no plane found) are reported in result structs instead, never thrown.
#include <stdexcept>
#include <string>

namespace kitchenmap {

// Bad input: a missing, empty, truncated or malformed file, or a value out of range.
// The message always names the file (or option) and the problem, on one line.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& what_is_bad, const std::string& problem)
      : std::runtime_error(what_is_bad + ": " + problem) {}
};

// An output that cannot be written (unwritable directory, full disk).
class OutputError : public std::runtime_error {
 public:
  OutputError(const std::string& path, const std::string& problem)
      : std::runtime_error(path + ": " + problem) {}
};

}  // namespace kitchenmap
