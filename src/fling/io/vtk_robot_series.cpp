// SPDX-License-Identifier: MIT
#include "fling/io/vtk_robot_series.hpp"

#include <cmath>

#include "fling/core/error.hpp"
#include "fling/io/output_file.hpp"
#include "fling/io/vtk_series.hpp"

namespace fling {
namespace {

void check_parents(const std::vector<int>& parent_of_link, const std::string& file) {
  const int num_links = static_cast<int>(parent_of_link.size());
  for (int l = 0; l < num_links; ++l) {
    const int p = parent_of_link[l];
    FLING_CHECK(p >= -1 && p < num_links && p != l, file, "parent_of_link[" + std::to_string(l) + "]",
                std::to_string(p), "expected -1 or another link's index below ", num_links);
  }
}

/// One Float64 3-vector per link: column `axis` of the rotation, or the translation when axis < 0.
void write_link_vectors(std::ostream& out, const char* name, const std::vector<Eigen::Isometry3d>& frames,
                        int axis) {
  out << "        <DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const Eigen::Isometry3d& f : frames) {
    const Vec3 v = axis < 0 ? Vec3(f.translation()) : Vec3(f.linear().col(axis));
    out << "          " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  }
  out << "        </DataArray>\n";
}

/// A connectivity/offsets pair for cells given as lists of point indices.
void write_cells(std::ostream& out, const char* section, const std::vector<std::vector<int>>& cells) {
  out << "      <" << section << ">\n"
      << "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const std::vector<int>& cell : cells) {
    out << "         ";
    for (int i : cell) out << ' ' << i;
    out << '\n';
  }
  out << "        </DataArray>\n"
      << "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  std::size_t offset = 0;
  for (const std::vector<int>& cell : cells) out << "          " << (offset += cell.size()) << '\n';
  out << "        </DataArray>\n"
      << "      </" << section << ">\n";
}

}  // namespace

std::vector<int> parent_links(const RobotModel& model) {
  std::vector<int> parents(model.links.size(), -1);
  for (std::size_t l = 0; l < model.links.size(); ++l) {
    const int j = l < model.parent_joint.size() ? model.parent_joint[l] : -1;
    if (j >= 0) parents[l] = model.joints[j].parent_link;
  }
  return parents;
}

void write_vtp_robot_frame(const std::string& path, const std::vector<Eigen::Isometry3d>& link_frames,
                           const std::vector<int>& parent_of_link, double time) {
  FLING_CHECK(link_frames.size() == parent_of_link.size(), path, "link_frames", std::to_string(link_frames.size()),
              "expected one frame per link (", parent_of_link.size(), ")");
  check_parents(parent_of_link, path);
  std::vector<std::vector<int>> verts, lines;
  for (int l = 0; l < static_cast<int>(parent_of_link.size()); ++l) {
    verts.push_back({l});
    if (parent_of_link[l] >= 0) lines.push_back({parent_of_link[l], l});
  }

  OutputFile file(path);
  std::ofstream& out = file.stream();
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      << "  <PolyData>\n"
      << "    <FieldData>\n"
      << "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">" << time
      << "</DataArray>\n"
      << "    </FieldData>\n"
      << "    <Piece NumberOfPoints=\"" << link_frames.size() << "\" NumberOfVerts=\"" << verts.size()
      << "\" NumberOfLines=\"" << lines.size() << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
      << "      <PointData Vectors=\"z_axis\">\n";
  write_link_vectors(out, "x_axis", link_frames, 0);
  write_link_vectors(out, "y_axis", link_frames, 1);
  write_link_vectors(out, "z_axis", link_frames, 2);
  out << "      </PointData>\n"
      << "      <Points>\n";
  write_link_vectors(out, "Points", link_frames, -1);
  out << "      </Points>\n";
  write_cells(out, "Verts", verts);
  write_cells(out, "Lines", lines);
  out << "    </Piece>\n"
      << "  </PolyData>\n"
      << "</VTKFile>\n";
  file.close();
}

std::string write_robot_series(const std::string& dir, const std::string& name,
                               const std::vector<std::vector<Eigen::Isometry3d>>& link_frames_per_frame,
                               const std::vector<int>& parent_of_link, double time_step, int stride) {
  detail::check_plain_name(name, "/\\", dir, "series name");
  FLING_CHECK(stride >= 1, dir, "every", std::to_string(stride), "the frame stride must be >= 1");
  FLING_CHECK(std::isfinite(time_step) && time_step > 0.0, dir, "time_step", std::to_string(time_step),
              "must be positive");
  check_parents(parent_of_link, dir);
  for (std::size_t k = 0; k < link_frames_per_frame.size(); ++k)
    FLING_CHECK(link_frames_per_frame[k].size() == parent_of_link.size(), dir,
                "link_frames_per_frame[" + std::to_string(k) + "]", std::to_string(link_frames_per_frame[k].size()),
                "expected one frame per link (", parent_of_link.size(), ")");
  ensure_directory(dir);

  std::vector<std::string> files;
  std::vector<double> times;
  for (std::size_t k = 0; k < link_frames_per_frame.size(); ++k) {
    if (k % static_cast<std::size_t>(stride) != 0 && k + 1 != link_frames_per_frame.size()) continue;
    files.push_back(vtk_frame_name(name, static_cast<int>(k), ".vtp"));
    times.push_back(static_cast<double>(k) * time_step);
    write_vtp_robot_frame(path_in(dir, files.back()), link_frames_per_frame[k], parent_of_link, times.back());
  }
  const std::string pvd = path_in(dir, name + ".pvd");
  write_pvd_collection(pvd, files, times);
  return pvd;
}

}  // namespace fling
