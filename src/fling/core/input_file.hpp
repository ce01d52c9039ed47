// SPDX-License-Identifier: MIT
#pragma once
/// Reading an input file whole, safely: only a regular file (not a directory, device, FIFO or socket; a symlink
/// is followed, a symlink loop is an error) of at most a given size, so that a scene pointing at /dev/zero or a
/// FIFO fails at once instead of hanging, and every failure is an InputError naming the file.
#include <cstddef>
#include <string>
#include <string_view>

namespace fling {

/// Upper bounds on what one input file may hold, bytes. Far above any real scene, URDF or joint trajectory
/// (the largest in the repository is ~100 kB); a mesh may be larger.
inline constexpr std::size_t kMaxTextInputBytes = std::size_t{64} << 20;   ///< JSON, URDF, CSV: 64 MiB
inline constexpr std::size_t kMaxMeshInputBytes = std::size_t{1} << 30;    ///< .msh, .node, .ele: 1 GiB

/// The whole content of `path`.
/// @param what       what the file is, for messages ("scene file", "URDF file", …)
/// @param max_bytes  larger files are refused before anything is read
/// @throws InputError(path, "", value, message) when the file is missing, unreadable, not a regular file, a
///         symlink loop, larger than max_bytes, or cannot be read completely.
std::string read_input_file(const std::string& path, std::string_view what, std::size_t max_bytes);

/// Why `path` cannot be read as an input file ("not found", "is a directory", "a symlink loop", …), or ""
/// when it is a regular file. For messages that name the field the path came from; read_input_file checks
/// again on the file it opens.
std::string input_file_problem(const std::string& path);

/// Whether `path` names a regular file (following symlinks), without throwing on a symlink loop or a
/// permission problem (std::filesystem::is_regular_file(path) throws there).
bool is_regular_input_file(const std::string& path);

}  // namespace fling
