// SPDX-License-Identifier: MIT
#pragma once
/// Errors in three tiers: `assert` for invariants; `InputError` (thrown) for bad input at the edges, naming the
/// file, the field and the value; numerical outcomes as status values in results (never thrown).
#include <sstream>
#include <stdexcept>
#include <string>

namespace fling {

/// Bad input from a user: a scene, mesh, robot file or option. `what()` is one line:
/// "FILE: FIELD = VALUE: MESSAGE" (parts that are empty are left out).
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string field, std::string value, std::string message);
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& value() const { return value_; }
  const std::string& message() const { return message_; }

  /// The same error with the file (and a prefix for the field) filled in, for loaders that learn where
  /// they are only higher up.
  InputError located(const std::string& file, const std::string& field_prefix = "") const;

 private:
  std::string file_, field_, value_, message_;
};

namespace detail {
template <class... Args>
std::string concat(const Args&... args) {
  std::ostringstream s;
  (s << ... << args);
  return s.str();
}
}  // namespace detail

}  // namespace fling

/// Throws fling::InputError(file, field, value, message...) unless `cond` holds.
#define FLING_CHECK(cond, file, field, value, ...)                                           \
  do {                                                                                       \
    if (!(cond)) throw ::fling::InputError((file), (field), (value), ::fling::detail::concat(__VA_ARGS__)); \
  } while (0)
