// SPDX-License-Identifier: MIT
#pragma once
/// The numbers of a C3D file (https://www.c3d.org): 16-bit words and 32-bit floats in the byte order and float
/// format of the processor that wrote it, read from a byte buffer with every access bounds-checked, so that a
/// truncated or lying file becomes an InputError naming the field instead of a read past the end.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

namespace fling {

/// The processor type of byte 4 of the parameter section (83 + n).
enum class C3dProcessor {
  intel,  ///< 84: little-endian words, IEEE floats
  dec,    ///< 85: little-endian words, DEC (VAX F) floats
  mips,   ///< 86: big-endian words and IEEE floats (MIPS, SGI)
};

/// The C3D processor for the byte `code`, or InputError(file, "parameters/processor", code) for any other.
C3dProcessor c3d_processor(int code, const std::string& file);

/// A DEC (VAX F) float given as its two 16-bit words in storage order: the first holds the sign, the 8-bit
/// exponent (bias 128) and the top 7 bits of the fraction, the second the low 16 bits; the value is
/// ±0.1f × 2^(e−128) with a hidden leading bit, so every DEC float is a finite double. An exponent of 0 is zero
/// with the sign bit clear and the "reserved operand" (no number: NaN here) with it set.
double dec_float_value(std::uint16_t first_word, std::uint16_t second_word);

/// The bytes of a C3D file and how to read its numbers. Offsets are bytes from the start of the file; every
/// read checks that it lies inside, else InputError(file, field, offset, "… past the end of the file").
class C3dBytes {
 public:
  C3dBytes(std::string_view bytes, std::string file) : bytes_(bytes), file_(std::move(file)) {}

  std::size_t size() const { return bytes_.size(); }
  const std::string& file() const { return file_; }
  C3dProcessor processor() const { return processor_; }
  void set_processor(C3dProcessor p) { processor_ = p; }

  /// Throws the InputError above unless [offset, offset + count) lies in the file.
  void require(std::uint64_t offset, std::uint64_t count, const std::string& field) const;

  std::uint8_t byte(std::uint64_t offset, const std::string& field) const;
  std::int8_t signed_byte(std::uint64_t offset, const std::string& field) const;
  std::uint16_t word(std::uint64_t offset, const std::string& field) const;  ///< 16 bits, unsigned
  std::int16_t int16(std::uint64_t offset, const std::string& field) const;
  /// A 32-bit float in the processor's format, as a double (NaN and ±inf pass through: callers check).
  double real(std::uint64_t offset, const std::string& field) const;
  std::string_view text(std::uint64_t offset, std::uint64_t count, const std::string& field) const;

 private:
  std::string_view bytes_;
  std::string file_;
  C3dProcessor processor_ = C3dProcessor::intel;
};

}  // namespace fling
