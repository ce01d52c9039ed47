// SPDX-License-Identifier: MIT
#pragma once
/// ParaView output of a simulated object: one VTK XML UnstructuredGrid file (.vtu, ASCII, doubles with 17
/// significant digits) per frame and a .pvd collection that lists the frames with their times, so ParaView
/// opens the whole motion as one time series.
#include <string>
#include <vector>

#include "fling/core/types.hpp"
#include "fling/mesh/tet_mesh.hpp"

namespace fling {

/// Writes one frame as a .vtu file. Points are the current positions x; tets become VTK_TETRA cells (type 10)
/// with the TetMesh node order (positively oriented, as VTK expects). A mesh with no tets is a set of point
/// masses: each node becomes a VTK_VERTEX cell (type 1). Point data: "displacement" (x − rest, m) and
/// "velocity" (m/s); field data "TimeValue" (s).
/// @param path      file to write (its directory is created if missing)
/// @param x         3·#nodes, current positions stacked node by node, m
/// @param velocity  3·#nodes, m/s
/// @param time      s
/// @throws InputError naming the path when the file cannot be written, or a size that does not match the mesh.
void write_vtu_frame(const std::string& path, const TetMesh& mesh, const VecX& x, const VecX& velocity,
                     double time);

/// Writes a .pvd collection: one DataSet per file, with `timestep` = times[k] (s). `files` are written as
/// given, so make them relative to the .pvd's directory to keep the output movable.
/// @throws InputError naming the path when it cannot be written, or when the sizes differ.
void write_pvd_collection(const std::string& path, const std::vector<std::string>& files,
                          const std::vector<double>& times);

/// File name of frame k of a series: "<name>_<k>.vtu" with k zero-padded to at least 4 digits, so the files
/// sort in time order.
std::string vtk_frame_name(const std::string& name, int k, const std::string& extension);

/// Writes the states x_0 … x_n of `mesh` as `dir/<name>_0000.vtu` … and `dir/<name>.pvd`; frame k is at
/// time k·h. Velocities are backward differences v_k = (x_k − x_{k−1})/h; v_0 uses `state_before_first`
/// (x_{−1}) when given and is zero otherwise (a start at rest). Creates `dir` if missing.
/// @param dir                 output directory
/// @param name                base name of the files; non-empty, no '/', '\\' or control characters
/// @param states              each 3·#nodes, m (e.g. Trajectory::states)
/// @param time_step           h > 0, s
/// @param state_before_first  empty, or 3·#nodes, m
/// @param stride              write every stride-th frame (and the last), ≥ 1; file k stays frame k
/// @return path of the .pvd file
/// @throws InputError naming the directory or file that cannot be written, or the state of the wrong size.
std::string write_vtk_series(const std::string& dir, const std::string& name, const TetMesh& mesh,
                             const std::vector<VecX>& states, double time_step,
                             const VecX& state_before_first = VecX(), int stride = 1);

}  // namespace fling
