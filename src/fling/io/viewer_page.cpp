// SPDX-License-Identifier: MIT
#include "fling/io/viewer_page.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "fling/io/output_file.hpp"

namespace fling {
namespace {

using nlohmann::json;

// Rounded values print short: nlohmann writes the shortest decimal that reads back the same double, and
// dividing by an exact power of ten (not multiplying by its inexact inverse) lands on that decimal.
double rounded(double value, double resolution) {
  const double scale = std::round(1.0 / resolution);
  return std::round(value * scale) / scale;
}

json vec3(const Vec3& v, double resolution) {
  return json::array({rounded(v.x(), resolution), rounded(v.y(), resolution), rounded(v.z(), resolution)});
}

// Every s-th frame, and the last.
std::vector<int> kept_frames(int frames, int stride) {
  std::vector<int> kept;
  for (int k = 0; k < frames; k += stride) kept.push_back(k);
  if (frames > 0 && kept.back() != frames - 1) kept.push_back(frames - 1);
  return kept;
}

json link_json(const ViewerData& data, const std::vector<int>& kept, double resolution) {
  if (data.link_frames.empty()) return nullptr;
  json frames = json::array();
  for (int k : kept) {
    // Per link: origin (m) then the rotation as a quaternion x, y, z, w (three.js order).
    json values = json::array();
    for (const Eigen::Isometry3d& frame : data.link_frames[static_cast<size_t>(k)]) {
      const Eigen::Quaterniond q(frame.rotation());
      const Vec3 origin = frame.translation();
      for (int i = 0; i < 3; ++i) values.push_back(rounded(origin[i], resolution));
      for (double c : {q.x(), q.y(), q.z(), q.w()}) values.push_back(rounded(c, 1e-5));
    }
    frames.push_back(std::move(values));
  }
  return {{"kind", data.links_are_robot ? "robot" : "handles"},
          {"names", data.link_names},
          {"parents", data.link_parents},
          {"frames", std::move(frames)}};
}

json cables_json(const ViewerData& data, const std::vector<int>& kept, double resolution) {
  json out = json::array();
  for (const ViewerCable& c : data.cables) {
    json anchors = json::array();
    for (int k : kept) anchors.push_back(vec3(c.anchors.at(static_cast<size_t>(k)), resolution));
    out.push_back({{"node", c.node}, {"rest_length", c.rest_length}, {"anchors", std::move(anchors)}});
  }
  return out;
}

json targets_json(const ViewerData& data, double resolution) {
  json out = json::array();
  for (const ViewerTarget& t : data.targets) {
    json points = json::array();
    for (const Vec3& p : t.points) points.push_back(vec3(p, resolution));
    json j = {{"name", t.name}, {"kind", t.kind}, {"step", t.step}, {"time", t.step * data.time_step},
              {"nodes", t.nodes}, {"points", std::move(points)}};
    if (t.kind == "velocity") j["direction"] = vec3(t.direction, 1e-6);
    out.push_back(std::move(j));
  }
  return out;
}

json predictions_json(const ViewerData& data, double resolution) {
  json out = json::array();
  for (const ViewerPrediction& p : data.predictions) {
    json points = json::array();
    for (const Vec3& x : p.points) points.push_back(vec3(x, resolution));
    out.push_back({{"name", p.name}, {"time", p.time}, {"points", std::move(points)}});
  }
  return out;
}

}  // namespace

int viewer_frame_stride(long long frames, long long values_per_frame, const ViewerPageOptions& options) {
  const long long total = frames * std::max(1LL, values_per_frame);
  const long long budget = std::max(1LL, options.max_position_values);
  return total <= budget ? 1 : static_cast<int>((total + budget - 1) / budget);
}

std::string viewer_json(const ViewerData& data, const ViewerPageOptions& options) {
  const double res = options.position_resolution;
  const int frames = static_cast<int>(data.states.size());
  const long long per_frame = frames > 0 ? static_cast<long long>(data.states[0].size()) : 0;
  const int stride = viewer_frame_stride(frames, per_frame, options);
  const std::vector<int> kept = kept_frames(frames, stride);

  json positions = json::array();
  json steps = json::array();
  json times = json::array();
  for (int k : kept) {
    const VecX& x = data.states[static_cast<size_t>(k)];
    json values = json::array();
    for (Eigen::Index i = 0; i < x.size(); ++i) values.push_back(rounded(x[i], res));
    positions.push_back(std::move(values));
    steps.push_back(k);
    times.push_back(k * data.time_step);
  }
  json triangles = json::array();
  for (Eigen::Index f = 0; f < data.surface.rows(); ++f)
    for (int c = 0; c < 3; ++c) triangles.push_back(data.surface(f, c));
  json planes = json::array();
  for (const ViewerPlane& p : data.planes)
    planes.push_back({{"normal", vec3(p.normal, 1e-9)}, {"offset", rounded(p.offset, res)}});
  json convergence = nullptr;
  if (!data.convergence.empty()) {
    convergence = json::array();
    for (const ViewerIteration& l : data.convergence)
      convergence.push_back({{"iteration", l.iteration}, {"objective", l.objective}, {"gradient_norm", l.gradient_norm}});
  }
  json doc = {
      {"format", "fling-viewer-1"},
      {"name", data.name},
      {"description", data.description},
      {"command", data.command},
      {"time_step", data.time_step},
      {"frames", {{"count", kept.size()}, {"steps", std::move(steps)}, {"times", std::move(times)},
                  {"stride", stride}, {"total", frames}}},
      {"mesh", {{"nodes", per_frame / 3}, {"triangles", std::move(triangles)}, {"positions", std::move(positions)}}},
      {"links", link_json(data, kept, res)},
      {"planes", std::move(planes)},
      {"cables", cables_json(data, kept, res)},
      {"targets", targets_json(data, res)},
      {"predictions", predictions_json(data, res)},
      {"convergence", std::move(convergence)},
  };
  return doc.dump();
}

std::string viewer_page(const ViewerData& data, std::string_view script, const ViewerPageOptions& options) {
  // '<' only occurs inside JSON strings, where \u003c means the same: no "</script>" can end the data early.
  std::string doc;
  for (char c : viewer_json(data, options)) {
    if (c == '<') doc += "\\u003c";
    else doc += c;
  }
  std::string page;
  page.reserve(doc.size() + script.size() + 1024);
  page += "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  page += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  // An empty icon: otherwise the browser asks for favicon.ico next to the page.
  page += "<link rel=\"icon\" href=\"data:,\">\n";
  page += "<title>fling: " + detail::xml_escaped(data.name) + "</title>\n</head>\n<body>\n";
  page += "<script type=\"application/json\" id=\"fling-data\">" + doc + "</script>\n";
  if (script.empty())
    page += "<p>This fling was built without the viewer (FLING_BUILD_VIEWER=OFF): the data is in this file, "
            "the player is not.</p>\n";
  else
    page += "<script>" + std::string(script) + "</script>\n";
  page += "</body>\n</html>\n";
  return page;
}

void write_viewer_page(const std::string& path, const ViewerData& data, std::string_view script,
                       const ViewerPageOptions& options) {
  OutputFile file(path);
  file.stream() << viewer_page(data, script, options);
  file.close();
}

}  // namespace fling
