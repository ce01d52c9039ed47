// SPDX-License-Identifier: MIT
#include "fling/io/c3d_binary.hpp"

#include <bit>
#include <cmath>
#include <limits>

#include "fling/core/error.hpp"

namespace fling {

C3dProcessor c3d_processor(int code, const std::string& file) {
  switch (code) {
    case 84: return C3dProcessor::intel;
    case 85: return C3dProcessor::dec;
    case 86: return C3dProcessor::mips;
    default: break;
  }
  throw InputError(file, "parameters/processor", std::to_string(code),
                   "unknown processor type (84 Intel, 85 DEC, 86 MIPS)");
}

double dec_float_value(std::uint16_t first_word, std::uint16_t second_word) {
  const bool negative = (first_word & 0x8000u) != 0;
  const int exponent = (first_word >> 7) & 0xff;
  if (exponent == 0) return negative ? std::numeric_limits<double>::quiet_NaN() : 0.0;
  const std::uint32_t fraction = (std::uint32_t{first_word & 0x7fu} << 16) | second_word;
  // 0.1f in binary: the hidden bit is worth 1/2, the 23 stored bits follow it.
  const double magnitude = std::ldexp(static_cast<double>(fraction | 0x800000u), exponent - 128 - 24);
  return negative ? -magnitude : magnitude;
}

void C3dBytes::require(std::uint64_t offset, std::uint64_t count, const std::string& field) const {
  FLING_CHECK(offset <= bytes_.size() && count <= bytes_.size() - offset, file_, field,
              detail::concat("byte ", offset), "reads ", count, " bytes past the end of the file (", bytes_.size(),
              " bytes): truncated or a bad pointer");
}

std::uint8_t C3dBytes::byte(std::uint64_t offset, const std::string& field) const {
  require(offset, 1, field);
  return static_cast<std::uint8_t>(bytes_[offset]);
}

std::int8_t C3dBytes::signed_byte(std::uint64_t offset, const std::string& field) const {
  return static_cast<std::int8_t>(byte(offset, field));
}

std::uint16_t C3dBytes::word(std::uint64_t offset, const std::string& field) const {
  require(offset, 2, field);
  const auto b0 = static_cast<std::uint16_t>(static_cast<std::uint8_t>(bytes_[offset]));
  const auto b1 = static_cast<std::uint16_t>(static_cast<std::uint8_t>(bytes_[offset + 1]));
  return processor_ == C3dProcessor::mips ? static_cast<std::uint16_t>((b0 << 8) | b1)
                                          : static_cast<std::uint16_t>((b1 << 8) | b0);
}

std::int16_t C3dBytes::int16(std::uint64_t offset, const std::string& field) const {
  return static_cast<std::int16_t>(word(offset, field));
}

double C3dBytes::real(std::uint64_t offset, const std::string& field) const {
  require(offset, 4, field);
  if (processor_ == C3dProcessor::dec) return dec_float_value(word(offset, field), word(offset + 2, field));
  std::uint32_t bits = 0;
  for (int i = 0; i < 4; ++i) {
    const auto b = static_cast<std::uint32_t>(static_cast<std::uint8_t>(bytes_[offset + i]));
    bits |= processor_ == C3dProcessor::mips ? b << (8 * (3 - i)) : b << (8 * i);
  }
  return static_cast<double>(std::bit_cast<float>(bits));
}

std::string_view C3dBytes::text(std::uint64_t offset, std::uint64_t count, const std::string& field) const {
  require(offset, count, field);
  return bytes_.substr(offset, count);
}

}  // namespace fling
