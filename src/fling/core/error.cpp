// SPDX-License-Identifier: MIT
#include "fling/core/error.hpp"

namespace fling {
namespace {
std::string format(const std::string& file, const std::string& field, const std::string& value,
                   const std::string& message) {
  std::string s;
  if (!file.empty()) s += file + ": ";
  if (!field.empty()) {
    s += field;
    if (!value.empty()) s += " = " + value;
    s += ": ";
  } else if (!value.empty()) {
    s += "'" + value + "': ";
  }
  s += message;
  return s;
}
}  // namespace

InputError::InputError(std::string file, std::string field, std::string value, std::string message)
    : std::runtime_error(format(file, field, value, message)),
      file_(std::move(file)),
      field_(std::move(field)),
      value_(std::move(value)),
      message_(std::move(message)) {}

InputError InputError::located(const std::string& file, const std::string& field_prefix) const {
  std::string field = field_;
  if (!field_prefix.empty()) field = field.empty() ? field_prefix : field_prefix + "/" + field;
  return InputError(file_.empty() ? file : file_, field, value_, message_);
}

}  // namespace fling
