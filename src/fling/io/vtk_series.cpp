// SPDX-License-Identifier: MIT
#include "fling/io/vtk_series.hpp"

#include <cmath>
#include <cstdio>

#include "fling/core/error.hpp"
#include "fling/io/output_file.hpp"

namespace fling {
namespace {

constexpr int kVtkVertex = 1;
constexpr int kVtkTetra = 10;

/// Writes a #nodes×3 Float64 DataArray from a stacked 3·#nodes vector.
void write_vectors(std::ostream& out, const char* name, const VecX& v) {
  out << "        <DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (Eigen::Index i = 0; i + 2 < v.size(); i += 3)
    out << "          " << v[i] << ' ' << v[i + 1] << ' ' << v[i + 2] << '\n';
  out << "        </DataArray>\n";
}

void check_state_size(const VecX& x, const TetMesh& mesh, const std::string& file, const std::string& field) {
  FLING_CHECK(x.size() == 3 * mesh.num_nodes(), file, field, std::to_string(x.size()),
              "expected 3*#nodes = ", 3 * mesh.num_nodes(), " entries");
}

}  // namespace

void write_vtu_frame(const std::string& path, const TetMesh& mesh, const VecX& x, const VecX& velocity,
                     double time) {
  check_state_size(x, mesh, path, "x");
  check_state_size(velocity, mesh, path, "velocity");
  const int n = mesh.num_nodes();
  const bool point_masses = mesh.num_tets() == 0;
  const int num_cells = point_masses ? n : mesh.num_tets();
  const int nodes_per_cell = point_masses ? 1 : 4;
  const VecX rest = Eigen::Map<const VecX>(mesh.rest.data(), 3 * n);  // MatX3 is row-major: node by node

  OutputFile file(path);
  std::ofstream& out = file.stream();
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      << "  <UnstructuredGrid>\n"
      << "    <FieldData>\n"
      << "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">" << time
      << "</DataArray>\n"
      << "    </FieldData>\n"
      << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << num_cells << "\">\n"
      << "      <PointData Vectors=\"displacement\">\n";
  const VecX displacement = x - rest;
  write_vectors(out, "displacement", displacement);
  write_vectors(out, "velocity", velocity);
  out << "      </PointData>\n"
      << "      <Points>\n";
  write_vectors(out, "Points", x);
  out << "      </Points>\n"
      << "      <Cells>\n"
      << "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (int c = 0; c < num_cells; ++c) {
    out << "          ";
    if (point_masses) {
      out << c;
    } else {
      out << mesh.tets(c, 0) << ' ' << mesh.tets(c, 1) << ' ' << mesh.tets(c, 2) << ' ' << mesh.tets(c, 3);
    }
    out << '\n';
  }
  out << "        </DataArray>\n"
      << "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (int c = 0; c < num_cells; ++c) out << "          " << (c + 1) * nodes_per_cell << '\n';
  out << "        </DataArray>\n"
      << "        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (int c = 0; c < num_cells; ++c) out << "          " << (point_masses ? kVtkVertex : kVtkTetra) << '\n';
  out << "        </DataArray>\n"
      << "      </Cells>\n"
      << "    </Piece>\n"
      << "  </UnstructuredGrid>\n"
      << "</VTKFile>\n";
  file.close();
}

void write_pvd_collection(const std::string& path, const std::vector<std::string>& files,
                          const std::vector<double>& times) {
  FLING_CHECK(files.size() == times.size(), path, "times", std::to_string(times.size()),
              "expected one time per file (", files.size(), ")");
  OutputFile file(path);
  std::ofstream& out = file.stream();
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <Collection>\n";
  for (std::size_t k = 0; k < files.size(); ++k)
    out << "    <DataSet timestep=\"" << times[k] << "\" group=\"\" part=\"0\" file=\"" << detail::xml_escaped(files[k])
        << "\"/>\n";
  out << "  </Collection>\n"
      << "</VTKFile>\n";
  file.close();
}

std::string vtk_frame_name(const std::string& name, int k, const std::string& extension) {
  char index[16];
  std::snprintf(index, sizeof index, "%04d", k);
  return name + "_" + index + extension;
}

std::string write_vtk_series(const std::string& dir, const std::string& name, const TetMesh& mesh,
                             const std::vector<VecX>& states, double time_step, const VecX& state_before_first,
                             int stride) {
  FLING_CHECK(stride >= 1, dir, "every", std::to_string(stride), "the frame stride must be >= 1");
  detail::check_plain_name(name, "/\\", dir, "series name");
  FLING_CHECK(std::isfinite(time_step) && time_step > 0.0, dir, "time_step", std::to_string(time_step),
              "must be positive");
  for (std::size_t k = 0; k < states.size(); ++k)
    check_state_size(states[k], mesh, dir, "states[" + std::to_string(k) + "]");
  if (state_before_first.size() != 0) check_state_size(state_before_first, mesh, dir, "state_before_first");
  ensure_directory(dir);

  std::vector<std::string> files;
  std::vector<double> times;
  VecX velocity(3 * mesh.num_nodes());
  for (std::size_t k = 0; k < states.size(); ++k) {
    if (k % static_cast<std::size_t>(stride) != 0 && k + 1 != states.size()) continue;
    if (k > 0) {
      velocity = (states[k] - states[k - 1]) / time_step;
    } else if (state_before_first.size() != 0) {
      velocity = (states[0] - state_before_first) / time_step;
    } else {
      velocity.setZero();
    }
    files.push_back(vtk_frame_name(name, static_cast<int>(k), ".vtu"));
    times.push_back(static_cast<double>(k) * time_step);
    write_vtu_frame(path_in(dir, files.back()), mesh, states[k], velocity, times.back());
  }
  const std::string pvd = path_in(dir, name + ".pvd");
  write_pvd_collection(pvd, files, times);
  return pvd;
}

}  // namespace fling
