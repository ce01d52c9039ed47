// SPDX-License-Identifier: MIT
#pragma once
/// Material identification from captured motion, the one entry point of `fling identify` and Python's
/// fling.identify(): fit material parameters θ (ident/material_parameters.hpp) so that the scene's simulated
/// markers match motion-capture data, min ½ Σ ‖marker_sim(t) − marker_data(t)‖² over the observed samples, by
/// Levenberg–Marquardt in log θ with the exact Jacobian (forward sensitivities through the implicit steps and
/// the initial equilibrium). docs/identification.md.
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "fling/ident/levenberg_marquardt.hpp"
#include "fling/ident/material_parameters.hpp"
#include "fling/ident/motion_data.hpp"
#include "fling/scene/scene.hpp"

namespace fling {

/// One motion: its data file and the scene that produced it (empty: the identification's scene). Every
/// motion's scene gets the same θ; only its handles / controls should differ.
struct MotionSource {
  std::string csv;
  std::string scene;
  std::string controls;  ///< the robot's joint trajectory CSV that drove it (empty: the scene's own controls)
};

struct ParameterBound {
  std::string name;
  double lower = 0;
  double upper = std::numeric_limits<double>::infinity();
};

struct IdentifySettings {
  std::vector<std::string> params;                       ///< names (ident/material_parameters.hpp), ≥ 1
  std::vector<std::pair<std::string, double>> initial;   ///< start values (default: the scene's)
  std::vector<ParameterBound> bounds;                    ///< optional, per parameter (> 0 in log space)
  std::string markers_csv;                               ///< the markers (ident/markers.hpp)
  std::vector<MotionSource> data;                        ///< fitted jointly, ≥ 1
  std::vector<MotionSource> validate;                    ///< held-out motions: RMS only
  double time_step = 0;                                  ///< h for the fit's rollouts (0: each scene's)
  LmOptions lm;
  /// Called after every iteration with the log and θ.
  std::function<void(const LmIteration&, const VecX& theta)> on_iteration;
};

struct IdentifiedParameter {
  MaterialParameter kind;
  std::string name, unit;
  double initial = 0, value = 0, standard_error = 0;
  double lower = 0, upper = std::numeric_limits<double>::infinity();
};

/// How well one motion is matched. RMS over observed coordinates (per coordinate, the loss's own unit) and
/// as 3-D distances (√3 times it for isotropic errors).
struct MotionFit {
  std::string file, scene;
  int samples = 0, observed = 0;
  double rms = 0, rms_distance = 0;  ///< m
  std::vector<double> marker_rms;    ///< per marker, per coordinate, m
  MotionData data;                   ///< as read
  MatX simulated;                    ///< the markers at data.times with the identified θ
  std::string failure;               ///< non-empty when the rollout failed (then no RMS)
};

struct IdentifyResult {
  std::string scene_file;
  std::vector<IdentifiedParameter> parameters;
  MatX correlation;              ///< of the estimates (p × p), from σ² (JᵀJ)⁻¹
  double sigma = 0;              ///< residual standard deviation √(Σr²/(m − p)), m
  int residuals = 0;             ///< m
  std::string status;            ///< LmResult::status
  int iterations = 0, evaluations = 0;
  double initial_cost = 0, cost = 0;  ///< ½Σr², m²
  std::vector<LmIteration> log;
  std::vector<MotionFit> fits, validations;
  std::vector<std::string> marker_names;
  double seconds = 0;
  bool converged() const { return status == "converged"; }
};

/// Runs the identification. InputError for bad input, naming the file and item: unknown parameter names, a
/// marker outside the mesh, a data file whose markers differ from the markers file, non-increasing times,
/// data beyond what the scene can simulate, a start value ≤ 0 (log space) or outside its bounds.
IdentifyResult identify_scene(const std::string& scene_path, const IdentifySettings& settings);

/// The loss ½ Σ r² (m²) at θ (the fitted parameters' values, in settings.params order) and, with `gradient`,
/// its exact gradient Jᵀr in θ: what identify_scene minimizes, for tests and scripts. NaN when a rollout fails.
double identification_loss(const std::string& scene_path, const IdentifySettings& settings, const VecX& theta,
                           VecX* gradient = nullptr);

/// The parameter file a scene includes with "material_override" (scene/material_override.hpp), as JSON text.
std::string identified_parameters_json(const IdentifyResult& result);
/// The whole report as JSON text (parameters, errors, correlations, per-marker residuals, the iteration log).
std::string identification_summary_json(const IdentifyResult& result);
/// A plot of the fit (SVG): each coordinate of every marker over time, data as dots, simulation as lines.
std::string identification_plot_svg(const IdentifyResult& result);

/// The markers of `markers_csv`, embedded in the scene's rest mesh, sampled from a simulation's states at
/// `rate` Hz with Gaussian noise (ident/motion_data.hpp capture_motion): what `fling simulate --markers` writes.
MotionData capture_scene_motion(const Scene& scene, const std::vector<VecX>& states, const std::string& markers_csv,
                                double rate, double noise, unsigned long long seed);

/// Writes `dir`/identified.json, identification.json, fit.svg and fit_<k>.csv / validate_<k>.csv (the simulated
/// markers in the data's format). Returns the paths written.
std::vector<std::string> write_identification_folder(const std::string& dir, const IdentifyResult& result);

}  // namespace fling
