// SPDX-License-Identifier: MIT
#pragma once
/// Limits on sizes that come from input, checked before anything is allocated: counts that must fit the
/// int indices the library uses, and memory that must fit the machine. Each check throws an InputError naming
/// the file, the field and the value, instead of an int overflow or std::bad_alloc later.
#include <cstdint>
#include <string>

namespace fling {

/// Node count whose 3·n degrees of freedom still fit an int (Eigen indices and the sparse matrices' int
/// indices).
inline constexpr std::int64_t kMaxNodes = 0x7fffffff / 3;
/// Tets, steps and other counts kept in an int, with head room for index arithmetic.
inline constexpr std::int64_t kMaxCount = 0x7fffffff / 16;

/// Time steps of a scene (a trajectory keeps a state per step).
inline constexpr std::int64_t kMaxSteps = kMaxCount;

/// Lower bounds on the memory a simulation needs, for the checks before allocation: per node (rest position,
/// masses, a few state-sized vectors), per tet (the 144 Hessian triplets of 16 bytes that each assembly
/// writes) and per node and step of a trajectory (the state and the step's own x and g, 3 doubles each).
inline constexpr double kBytesPerNode = 192;
inline constexpr double kBytesPerTet = 2304;
inline constexpr double kBytesPerNodeStep = 72;

/// Physical memory of this machine, bytes (a large default when it cannot be read).
std::int64_t physical_memory_bytes();

/// Throws InputError(file, field, value, …) unless 0 ≤ count ≤ max.
void check_count(std::int64_t count, std::int64_t max, const std::string& file, const std::string& field,
                 const std::string& value, const std::string& what);

/// Throws InputError(file, field, value, "… needs about X GB, more than this machine's Y GB") when `bytes`
/// exceeds the physical memory. `bytes` < 0 means it overflowed: too much in any case.
void check_memory(double bytes, const std::string& file, const std::string& field, const std::string& value,
                  const std::string& what);

}  // namespace fling
