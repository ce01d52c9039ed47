// SPDX-License-Identifier: MIT
#pragma once
/// The browser viewer's page (issue #9): a self-contained `index.html` = a small HTML shell, the result as a
/// JSON document in a <script type="application/json" id="fling-data">, and the bundled viewer script
/// (web/viewer/, three.js inlined at build time). It opens from disk with no server and no network.
/// The data is plain structs here; the command line fills them from a scene and a rollout.
#include <Eigen/Geometry>
#include <string>
#include <string_view>
#include <vector>

#include "fling/core/types.hpp"
#include "fling/mesh/tet_mesh.hpp"

namespace fling {

/// What a task term asks for, and when: a target point, a velocity of a node set's mean, or a placement of
/// each node of a set on its own point. Drawn as markers; its step is a "hit moment" on the timeline.
struct ViewerTarget {
  std::string name;
  std::string kind;          ///< "target", "velocity" or "placement"
  int step = 0;              ///< the state x_k the term reads
  std::vector<int> nodes;    ///< the node set whose mean (or whose nodes) the term reads
  std::vector<Vec3> points;  ///< target: one point; placement: one per node; velocity: none. m
  Vec3 direction = Vec3::Zero();  ///< velocity: the target velocity or the direction to maximize along (m/s or unit)
};

/// A contact plane {x : normal·x = offset} (the table, the ground).
struct ViewerPlane {
  Vec3 normal = Vec3::UnitZ();  ///< unit, pointing to the free side
  double offset = 0;            ///< m
};

/// A cable from its anchor (carried by a gripper or a handle) to a node: drawn as a line, taut or slack.
struct ViewerCable {
  int node = 0;
  double rest_length = 0;    ///< L, m: the cable is taut where ‖x_node − anchor‖ ≥ L
  std::vector<Vec3> anchors;  ///< the anchor's world position at every frame (as ViewerData::states), m
};

/// A predicted path of a node set's mean (the model's prediction beside a plant's motion: `fling execute`'s, or
/// each closed-loop update's): drawn as a dashed line, the latest one made by the shown frame's time bright.
struct ViewerPrediction {
  std::string name;
  double time = 0;          ///< when it was made, s
  std::vector<Vec3> points;  ///< from `time` on, m
};

/// A convergence log entry (objective per iteration).
struct ViewerIteration {
  int iteration = 0;
  double objective = 0;
  double gradient_norm = 0;
};

/// Everything the page shows. Frame k is the state x_k at t = k·h.
struct ViewerData {
  std::string name;         ///< the scene's name
  std::string description;  ///< the scene's description
  std::string command;      ///< "simulate" or "solve"
  double time_step = 0;     ///< h, s
  Faces surface;            ///< outward boundary triangles of the tet mesh (TetMesh::boundary); empty for a point mass
  std::vector<VecX> states;  ///< x_0 … x_k (#nodes·3 each), m
  /// Per frame, per link: world ← link transform (robot links or prescribed handles); empty when neither.
  std::vector<std::vector<Eigen::Isometry3d>> link_frames;
  std::vector<std::string> link_names;
  std::vector<int> link_parents;  ///< per link: parent index or −1; a robot draws a capsule from parent to link
  bool links_are_robot = false;   ///< false: handles (drawn as grippers only, no capsules)
  std::vector<ViewerPlane> planes;
  std::vector<ViewerCable> cables;
  std::vector<ViewerTarget> targets;
  std::vector<ViewerIteration> convergence;  ///< empty: no plot
  std::vector<ViewerPrediction> predictions;
};

struct ViewerPageOptions {
  /// Budget for node coordinates in the page (frames × nodes × 3). Above it every s-th frame is kept (and the
  /// last), the page says so; 2e6 values ≈ 16 MB of text, which a browser still opens in about a second.
  long long max_position_values = 2'000'000;
  double position_resolution = 1e-5;  ///< m: coordinates are rounded to this (a hundredth of a millimetre)
};

/// The stride of the frames the page keeps: 1 when frames × values_per_frame fits the budget.
int viewer_frame_stride(long long frames, long long values_per_frame, const ViewerPageOptions& options = {});

/// The page's JSON document (see web/viewer/src/data.js for its reader). Frames beyond the budget are
/// subsampled: "frames.steps" lists the step of each kept frame, "frames.stride" the stride.
std::string viewer_json(const ViewerData& data, const ViewerPageOptions& options = {});

/// index.html: `script` is the bundled viewer (empty: the page says the viewer was not built).
std::string viewer_page(const ViewerData& data, std::string_view script, const ViewerPageOptions& options = {});

/// Writes viewer_page to `path`. @throws InputError naming the path when it cannot be written.
void write_viewer_page(const std::string& path, const ViewerData& data, std::string_view script,
                       const ViewerPageOptions& options = {});

}  // namespace fling
