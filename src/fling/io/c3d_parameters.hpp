// SPDX-License-Identifier: MIT
#pragma once
/// The parameter section of a C3D file: a 4-byte header (its 4th byte the processor type) and a chain of group
/// and parameter records, each pointing at the next. Records are located and bounds-checked here; their values
/// are decoded on demand, because a reader needs a dozen of the hundreds a lab file holds.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "fling/io/c3d_binary.hpp"

namespace fling {

/// Where one parameter's values lie in the file, and their shape.
struct C3dParameter {
  std::string group, name;        ///< upper case (names are case-insensitive), e.g. "POINT", "RATE"
  int type = 0;                   ///< -1 char, 1 byte, 2 int16, 4 float
  std::vector<int> dims;          ///< up to 7, the first varying fastest; none for a scalar
  std::uint64_t data_offset = 0;  ///< byte of the first value in the file (all values lie inside the file)
  std::int64_t count = 1;         ///< product of dims (1 for a scalar): values, or characters for type −1

  std::string field() const { return group + ":" + name; }  ///< "POINT:RATE", for messages
};

struct C3dParameters {
  std::string file;
  std::vector<C3dParameter> parameters;  ///< in file order, those whose group is defined
  std::multimap<std::string, std::size_t> index;  ///< "GROUP:NAME" → position in `parameters`

  /// The parameter GROUP:NAME (case-insensitive), or nullptr; InputError naming it when it is defined twice.
  const C3dParameter* find(std::string_view group, std::string_view name) const;
};

/// The most a parameter section can span: its header counts its 512-byte blocks in one byte.
inline constexpr std::uint64_t kMaxC3dParameterBytes = 255 * 512;

/// Reads the records of the parameter section at byte `start` and sets the processor of `bytes` from its
/// header. Each "next" offset must point forward (so the chain cannot loop) and inside the file, each record
/// start within kMaxC3dParameterBytes of `start` (which bounds their number); the chain ends at a zero offset,
/// a zero name length or a zero group id. InputError(file, "parameters/…", …) for an
/// unknown processor, a record or its values past the end, a bad type or dimension, a group id used twice.
C3dParameters read_c3d_parameters(C3dBytes& bytes, std::uint64_t start);

/// Value `index` of a numeric parameter: int16 as signed, byte as unsigned; InputError naming the parameter
/// when it is text, the index is out of range, or a float is not finite.
double c3d_number(const C3dBytes& bytes, const C3dParameter& p, std::int64_t index = 0);
/// Value `index` as a count: int16 read as unsigned (C3D counts go to 65535), a float must be a whole number;
/// InputError naming the parameter unless it is ≥ 0.
std::int64_t c3d_count(const C3dBytes& bytes, const C3dParameter& p, std::int64_t index = 0);
/// The first `max_strings` strings of a char parameter (dims[0] characters each, as many as the other dims
/// give; a scalar or 1-D one is a single string), trimmed of blanks and NULs; InputError naming it when it is
/// not text. The bound keeps a lying dims list from making millions of strings.
std::vector<std::string> c3d_strings(const C3dBytes& bytes, const C3dParameter& p, std::int64_t max_strings);

}  // namespace fling
