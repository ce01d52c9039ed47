// SPDX-License-Identifier: MIT
#include "fling/robot/robot_markers.hpp"

#include "fling/core/error.hpp"
#include "fling/core/input_file.hpp"
#include "fling/io/csv_text.hpp"

namespace fling {

std::vector<RobotMarker> read_robot_markers_csv(const std::string& path, const RobotModel& model) {
  const std::string text = read_input_file(path, "robot markers file", kMaxTextInputBytes);
  const std::vector<CsvLine> lines = csv_lines(text);
  FLING_CHECK(!lines.empty() && lines.front().text == "name,link,x,y,z", path, "header",
              lines.empty() ? "" : std::string(lines.front().text), "expected name,link,x,y,z");
  std::vector<RobotMarker> out;
  for (size_t k = 1; k < lines.size(); ++k) {
    const std::string item = detail::concat("line ", lines[k].number);
    const std::vector<std::string_view> cells = csv_fields(lines[k].text);
    FLING_CHECK(cells.size() == 5, path, item, std::string(lines[k].text), "expected name,link,x,y,z");
    RobotMarker m;
    m.name = std::string(cells[0]);
    FLING_CHECK(!m.name.empty(), path, item, "", "the marker's name is empty");
    for (const RobotMarker& other : out) FLING_CHECK(other.name != m.name, path, item, m.name, "repeats a marker");
    try {
      m.point.link = link_id(model, std::string(cells[1]));
    } catch (const InputError& e) {
      throw InputError(path, item, std::string(cells[1]), "no such link in the robot (" + e.message() + ")");
    }
    for (int d = 0; d < 3; ++d) m.point.local[d] = csv_number(cells[2 + d], path, item + ", column " + "xyz"[d]);
    out.push_back(m);
  }
  FLING_CHECK(!out.empty(), path, "", "", "no markers in the robot markers file");
  return out;
}

}  // namespace fling
