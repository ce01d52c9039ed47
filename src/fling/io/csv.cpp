// SPDX-License-Identifier: MIT
#include "fling/io/csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include "fling/core/error.hpp"
#include "fling/core/input_file.hpp"
#include "fling/io/csv_text.hpp"
#include "fling/io/output_file.hpp"

namespace fling {
namespace {

/// The shortest text that reads back as `x` (for messages: 0.30000000000000004, not 0.3).
std::string shortest(double x) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, x);
  return ec == std::errc() ? std::string(buffer, end) : std::string("?");
}

std::string where(int line, int column, std::string_view name) {
  std::string s = "line " + std::to_string(line);
  if (column > 0) s += ", column " + std::to_string(column);
  if (!name.empty()) s += " (" + std::string(name) + ")";
  return s;
}


}  // namespace

void write_states_csv(const std::string& path, const std::vector<VecX>& states, double time_step,
                      int first_index) {
  FLING_CHECK(std::isfinite(time_step) && time_step > 0.0, path, "time_step", shortest(time_step),
              "must be positive");
  const Eigen::Index size = states.empty() ? 0 : states.front().size();
  for (std::size_t k = 0; k < states.size(); ++k)
    FLING_CHECK(states[k].size() == size && size % 3 == 0, path, "states[" + std::to_string(k) + "]",
                std::to_string(states[k].size()), "expected 3*#nodes entries, as states[0] (", size, ")");
  OutputFile file(path);
  std::ofstream& out = file.stream();
  out << "time";
  for (Eigen::Index i = 0; i < size / 3; ++i) out << ",x" << i << ",y" << i << ",z" << i;
  out << '\n';
  for (std::size_t k = 0; k < states.size(); ++k) {
    out << static_cast<double>(first_index + static_cast<long long>(k)) * time_step;
    for (Eigen::Index i = 0; i < size; ++i) out << ',' << states[k][i];
    out << '\n';
  }
  file.close();
}

JointTrajectory read_joint_trajectory_csv(const std::string& path) {
  return read_joint_trajectory_csv_text(read_input_file(path, "joint trajectory file", kMaxTextInputBytes), path);
}

JointTrajectory read_joint_trajectory_csv_text(std::string text, const std::string& path) {
  JointTrajectory traj;
  traj.source_file = path;

  const std::vector<CsvLine> lines = csv_lines(text);
  FLING_CHECK(!lines.empty(), path, "", "", "empty file (expected a header 'time,<joint names>')");
  const int line_number = lines.front().number;
  const std::vector<std::string_view> header = csv_fields(lines.front().text);
  FLING_CHECK(header[0] == "time", path, where(line_number, 1, ""), shown_token(header[0]),
              "expected 'time' as the first column of the header 'time,<joint names>'");
  FLING_CHECK(header.size() >= 2, path, where(line_number, 0, ""), "", "no joint columns after 'time'");
  std::unordered_map<std::string_view, int> column_of;
  for (std::size_t c = 1; c < header.size(); ++c) {
    const int column = static_cast<int>(c) + 1;
    FLING_CHECK(!header[c].empty(), path, where(line_number, column, ""), "", "empty joint name");
    const auto [it, inserted] = column_of.emplace(header[c], column);
    FLING_CHECK(inserted, path, where(line_number, column, ""), shown_token(header[c]),
                "duplicate joint name (also column ", it->second, ")");
    traj.joint_names.emplace_back(header[c]);
  }

  const int num_fields = static_cast<int>(header.size());
  std::vector<double> values;  // row by row
  int previous_line = 0;
  for (size_t k = 1; k < lines.size(); ++k) {
    const int line_number = lines[k].number;
    const std::vector<std::string_view> fields = csv_fields(lines[k].text);
    FLING_CHECK(static_cast<int>(fields.size()) == num_fields, path, where(line_number, 0, ""), "",
                "expected ", num_fields, " comma-separated fields (time and ", num_fields - 1, " joints), found ",
                fields.size());
    const double t = csv_number(fields[0], path, where(line_number, 1, "time"));
    FLING_CHECK(traj.times.empty() || t > traj.times.back(), path, where(line_number, 1, "time"), shown_token(fields[0]),
                "times must increase strictly (previous sample: ",
                traj.times.empty() ? std::string() : shortest(traj.times.back()), " on line ", previous_line, ")");
    traj.times.push_back(t);
    for (int c = 1; c < num_fields; ++c)
      values.push_back(csv_number(fields[c], path, where(line_number, c + 1, traj.joint_names[c - 1])));
    previous_line = line_number;
  }
  FLING_CHECK(!traj.times.empty(), path, "", "", "no samples after the header");

  traj.positions = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      values.data(), traj.num_samples(), traj.num_joints());
  return traj;
}

void write_joint_trajectory_csv(const std::string& path, const JointTrajectory& traj) {
  FLING_CHECK(traj.positions.rows() == traj.num_samples() && traj.positions.cols() == traj.num_joints(), path,
              "positions", std::to_string(traj.positions.rows()) + "x" + std::to_string(traj.positions.cols()),
              "expected #samples x #joints = ", traj.num_samples(), "x", traj.num_joints());
  FLING_CHECK(traj.num_joints() > 0 && traj.num_samples() > 0, path, "", "",
              "a joint trajectory needs at least one joint and one sample");
  std::unordered_map<std::string_view, int> seen;
  for (int j = 0; j < traj.num_joints(); ++j) {
    const std::string field = "joint_names[" + std::to_string(j) + "]";
    detail::check_plain_name(traj.joint_names[j], ",", path, field);
    FLING_CHECK(seen.emplace(traj.joint_names[j], j).second, path, field, traj.joint_names[j], "duplicate joint name");
  }
  for (int k = 0; k < traj.num_samples(); ++k) {
    const std::string field = "times[" + std::to_string(k) + "]";
    FLING_CHECK(std::isfinite(traj.times[k]), path, field, shortest(traj.times[k]), "must be finite");
    FLING_CHECK(k == 0 || traj.times[k] > traj.times[k - 1], path, field, shortest(traj.times[k]),
                "times must increase strictly");
  }
  FLING_CHECK(traj.positions.allFinite(), path, "positions", "", "must be finite");

  OutputFile file(path);
  std::ofstream& out = file.stream();
  out << "time";
  for (const std::string& name : traj.joint_names) out << ',' << name;
  out << '\n';
  for (int k = 0; k < traj.num_samples(); ++k) {
    out << traj.times[k];
    for (int j = 0; j < traj.num_joints(); ++j) out << ',' << traj.positions(k, j);
    out << '\n';
  }
  file.close();
}

MatX sample_joint_trajectory(const JointTrajectory& traj, const std::vector<double>& at_times) {
  const std::string& file = traj.source_file;
  FLING_CHECK(traj.num_samples() > 0 && traj.positions.rows() == traj.num_samples() &&
                  traj.positions.cols() == traj.num_joints(),
              file, "joint trajectory", "", "needs #samples > 0 and positions of #samples x #joints");
  const double first = traj.times.front();
  const double last = traj.times.back();
  MatX result(at_times.size(), traj.num_joints());
  for (std::size_t r = 0; r < at_times.size(); ++r) {
    const double t = at_times[r];
    const double tolerance = 1e-9 * std::max({1.0, std::abs(first), std::abs(last)});
    FLING_CHECK(std::isfinite(t) && t >= first - tolerance && t <= last + tolerance, file, "time",
                shortest(t), "outside the joint trajectory's time range [", shortest(first), ", ", shortest(last),
                "] s; the trajectory must cover the whole simulation");
    if (traj.num_samples() == 1) {
      result.row(r) = traj.positions.row(0);
      continue;
    }
    // Segment [i, i+1] with times[i] <= t (clamped to the first and last segment).
    const auto upper = std::upper_bound(traj.times.begin(), traj.times.end(), t);
    const int i = std::clamp(static_cast<int>(upper - traj.times.begin()) - 1, 0, traj.num_samples() - 2);
    const double w = std::clamp((t - traj.times[i]) / (traj.times[i + 1] - traj.times[i]), 0.0, 1.0);
    result.row(r) = (1.0 - w) * traj.positions.row(i) + w * traj.positions.row(i + 1);
  }
  return result;
}

}  // namespace fling
