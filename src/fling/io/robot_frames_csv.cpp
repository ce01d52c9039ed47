// SPDX-License-Identifier: MIT
#include "fling/io/robot_frames_csv.hpp"

#include <cmath>

#include "fling/core/error.hpp"
#include "fling/core/types.hpp"
#include "fling/io/output_file.hpp"

namespace fling {

void write_link_frames_csv(const std::string& path, const std::vector<std::string>& link_names,
                           const std::vector<std::vector<Eigen::Isometry3d>>& frames_per_step, double time_step) {
  FLING_CHECK(std::isfinite(time_step) && time_step > 0.0, path, "time_step", std::to_string(time_step),
              "must be positive");
  for (std::size_t l = 0; l < link_names.size(); ++l)
    detail::check_plain_name(link_names[l], ",", path, "link_names[" + std::to_string(l) + "]");
  for (std::size_t k = 0; k < frames_per_step.size(); ++k)
    FLING_CHECK(frames_per_step[k].size() == link_names.size(), path, "frames_per_step[" + std::to_string(k) + "]",
                std::to_string(frames_per_step[k].size()), "expected one frame per link (", link_names.size(), ")");

  OutputFile file(path);
  std::ofstream& out = file.stream();
  out << "time,link,px,py,pz,qw,qx,qy,qz\n";
  for (std::size_t k = 0; k < frames_per_step.size(); ++k) {
    const double time = static_cast<double>(k) * time_step;
    for (std::size_t l = 0; l < link_names.size(); ++l) {
      const Eigen::Isometry3d& frame = frames_per_step[k][l];
      const Vec3 p = frame.translation();
      Eigen::Quaterniond q(frame.linear());
      q.normalize();
      if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // q and −q are the same rotation; pick one
      out << time << ',' << link_names[l] << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',' << q.w() << ','
          << q.x() << ',' << q.y() << ',' << q.z() << '\n';
    }
  }
  file.close();
}

}  // namespace fling
