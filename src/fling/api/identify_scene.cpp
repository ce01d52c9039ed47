// SPDX-License-Identifier: MIT
#include "fling/api/identify_scene.hpp"

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "fling/core/error.hpp"
#include "fling/core/serial_products.hpp"
#include "fling/io/motion_file.hpp"
#include "fling/io/output_file.hpp"
#include "fling/scene/material_override.hpp"
#include "fling/scene/scene.hpp"

namespace fling {
namespace {

struct Motion {
  MotionSource source;
  SceneSpec spec;
  MotionData data;
  std::vector<Eigen::Index> rows, cols;  ///< the observed entries of data.values
  VecX observed;
};

struct Evaluation {
  VecX r;
  MatX J;  ///< ∂r/∂θ
  MatX simulated;
  std::string failure;
};

Motion load_motion(const MotionSource& source, const SceneSpec& base, const std::vector<Marker>& markers) {
  Motion m;
  m.source = source;
  m.spec = source.scene.empty() ? base : read_scene(source.scene);
  m.data = read_motion_file(source.csv);  // .csv or .c3d
  check_motion_markers(m.data, markers);
  FLING_CHECK(m.data.times[0] >= 0, source.csv, "times[0]", std::to_string(m.data.times[0]),
              "capture times start at t >= 0 (the scene's t = 0)");
  std::vector<double> values;
  for (Eigen::Index r = 0; r < m.data.values.rows(); ++r)
    for (Eigen::Index c = 0; c < m.data.values.cols(); ++c)
      if (!std::isnan(m.data.values(r, c))) {
        m.rows.push_back(r);
        m.cols.push_back(c);
        values.push_back(m.data.values(r, c));
      }
  FLING_CHECK(!values.empty(), source.csv, "", "", "no observed samples");
  m.observed = Eigen::Map<const VecX>(values.data(), static_cast<Eigen::Index>(values.size()));
  return m;
}

/// Simulates one motion with θ; with `jacobian`, also ∂r/∂θ. False (and out.failure) when the scene cannot be
/// built at θ (its equilibrium fails) or a step does not converge.
bool simulate_motion_at(const Motion& m, const std::vector<MaterialParameter>& params, const VecX& theta, double h_override,
                        const std::vector<Marker>& markers, bool jacobian, Evaluation& out) {
  SceneSpec spec = m.spec;
  for (size_t j = 0; j < params.size(); ++j) set_material_parameter(spec, params[j], theta[static_cast<Eigen::Index>(j)]);
  if (h_override > 0) spec.time_step = h_override;
  const double h = spec.time_step;
  spec.steps = std::max(3, static_cast<int>(std::ceil(m.data.times[m.data.times.size() - 1] / h - 1e-9)));
  Scene scene;
  try {
    scene = build_scene(spec);
  } catch (const InputError& e) {
    out.failure = e.what();
    return false;
  }
  std::vector<VecX> anchors;
  if (scene.has_robot()) {
    bool held = false;
    const MatX U = scene_controls(scene, m.source.controls, held);
    anchors = scene.step_anchors(&U);
  } else {
    anchors = scene.step_anchors();
  }
  RolloutOptions options;
  options.keep_step_data = jacobian;
  Trajectory traj = rollout(*scene.model, scene.initial_history, anchors, options);
  if (!traj.ok()) {
    out.failure = traj.failure_message(h);
    return false;
  }
  out.simulated = sample_markers(markers, traj.states, h, m.data.times);
  const Eigen::Index count = m.observed.size(), np = static_cast<Eigen::Index>(params.size());
  out.r.resize(count);
  for (Eigen::Index i = 0; i < count; ++i) out.r[i] = out.simulated(m.rows[i], m.cols[i]) - m.observed[i];
  if (!jacobian) return true;

  const StepModel& model = *scene.model;
  MatX dx0 = MatX::Zero(model.system().num_dofs(), np);
  if (spec.initial_state == InitialState::equilibrium &&
      !equilibrium_parameter_sensitivity(model, scene.initial_history[0], scene.anchors_at(0.0), params, theta, dx0)) {
    out.failure = "the initial equilibrium's stiffness is not positive definite";
    return false;
  }
  const std::vector<MatX> S = parameter_sensitivities(model, traj, anchors, params, theta, dx0);
  out.J.setZero(count, np);
  const int n = traj.num_steps();
  for (Eigen::Index i = 0; i < count; ++i) {
    const TimeStencil s = time_stencil(m.data.times[m.rows[i]], h, n);
    const Marker& marker = markers[static_cast<size_t>(m.cols[i] / 3)];
    const int coord = static_cast<int>(m.cols[i] % 3);
    for (int w = 0; w < 4; ++w) {
      if (s.weights[w] == 0.0) continue;
      const MatX& Sk = S[static_cast<size_t>(s.first + w)];
      for (int a = 0; a < 4; ++a)
        if (marker.weights[a] != 0.0) out.J.row(i) += (s.weights[w] * marker.weights[a]) * Sk.row(3 * marker.nodes[a] + coord);
    }
  }
  return true;
}

/// simulate_motion_at, with any error at a trial θ (a non-finite value, a scene that cannot be built) a failed
/// evaluation: it runs inside a parallel loop, where nothing may escape.
bool simulate_motion(const Motion& m, const std::vector<MaterialParameter>& params, const VecX& theta, double h_override,
                     const std::vector<Marker>& markers, bool jacobian, Evaluation& out) {
  out.failure.clear();
  if (!theta.allFinite() || (theta.array() <= 0).any()) {
    out.failure = "a parameter is not a positive finite number";
    return false;
  }
  try {
    return simulate_motion_at(m, params, theta, h_override, markers, jacobian, out);
  } catch (const std::exception& e) {
    out.failure = e.what();
    return false;
  }
}

MotionFit make_fit(const Motion& m, const Evaluation& e, bool ok) {
  MotionFit f;
  f.file = m.source.csv;
  f.scene = m.source.scene;
  f.samples = static_cast<int>(m.data.times.size());
  f.observed = static_cast<int>(m.observed.size());
  f.data = m.data;
  if (!ok) {
    f.failure = e.failure;
    return f;
  }
  f.simulated = e.simulated;
  f.rms = std::sqrt(e.r.squaredNorm() / static_cast<double>(e.r.size()));
  f.rms_distance = std::sqrt(3.0) * f.rms;
  const int markers = m.data.num_markers();
  std::vector<double> sum(static_cast<size_t>(markers), 0.0);
  std::vector<int> count(static_cast<size_t>(markers), 0);
  for (Eigen::Index i = 0; i < e.r.size(); ++i) {
    sum[static_cast<size_t>(m.cols[i] / 3)] += e.r[i] * e.r[i];
    ++count[static_cast<size_t>(m.cols[i] / 3)];
  }
  for (int j = 0; j < markers; ++j) f.marker_rms.push_back(count[j] ? std::sqrt(sum[j] / count[j]) : 0.0);
  return f;
}

/// What identify_scene and identification_loss set up from the settings.
struct Setup {
  SceneSpec base;
  std::vector<MaterialParameter> params;
  std::vector<Marker> markers;
  std::vector<Motion> motions, held_out;
};

Setup prepare(const std::string& scene_path, const IdentifySettings& settings) {
  FLING_CHECK(!settings.params.empty(), "", "--params", "", "name at least one parameter to fit");
  FLING_CHECK(!settings.data.empty(), "", "--data", "", "give at least one motion file");
  FLING_CHECK(!settings.markers_csv.empty(), "", "--markers", "", "the markers file is required");
  FLING_CHECK(settings.time_step >= 0, "", "--time-step", std::to_string(settings.time_step), "must be positive");
  Setup s;
  s.base = read_scene(scene_path);
  for (const std::string& name : settings.params) {
    const MaterialParameter p = parse_material_parameter(name, "--params");
    for (MaterialParameter q : s.params) FLING_CHECK(q != p, "", "--params", name, "the parameter is named twice");
    s.params.push_back(p);
  }
  // Markers are embedded in the rest mesh, which θ does not change.
  const Scene rest_scene = build_scene(s.base);
  s.markers = locate_markers(rest_scene.mesh, read_markers_csv(settings.markers_csv), settings.markers_csv);
  for (const MotionSource& m : settings.data) s.motions.push_back(load_motion(m, s.base, s.markers));
  for (const MotionSource& m : settings.validate) s.held_out.push_back(load_motion(m, s.base, s.markers));
  return s;
}

}  // namespace

double identification_loss(const std::string& scene_path, const IdentifySettings& settings, const VecX& theta,
                           VecX* gradient) {
  const Setup s = prepare(scene_path, settings);
  FLING_CHECK(theta.size() == static_cast<Eigen::Index>(s.params.size()), "", "theta", std::to_string(theta.size()),
              "expected one value per parameter (", s.params.size(), ")");
  double loss = 0;
  if (gradient) gradient->setZero(theta.size());
  for (const Motion& m : s.motions) {
    Evaluation e;
    if (!simulate_motion(m, s.params, theta, settings.time_step, s.markers, gradient != nullptr, e)) return NAN;
    loss += 0.5 * e.r.squaredNorm();
    if (gradient) *gradient += e.J.transpose() * e.r;
  }
  return loss;
}

IdentifyResult identify_scene(const std::string& scene_path, const IdentifySettings& settings) {
  const SerialEigenProducts serial_products;
  const auto start = std::chrono::steady_clock::now();
  const Setup setup = prepare(scene_path, settings);
  const SceneSpec& base = setup.base;
  const std::vector<MaterialParameter>& params = setup.params;
  const std::vector<Marker>& markers = setup.markers;
  const std::vector<Motion>& motions = setup.motions;
  const std::vector<Motion>& held_out = setup.held_out;
  IdentifyResult result;
  result.scene_file = scene_path;
  const Eigen::Index np = static_cast<Eigen::Index>(params.size());
  VecX theta0(np), lower(np), upper(np);
  for (Eigen::Index j = 0; j < np; ++j) {
    IdentifiedParameter ip;
    ip.kind = params[static_cast<size_t>(j)];
    ip.name = std::string(to_string(ip.kind));
    ip.unit = std::string(parameter_unit(ip.kind));
    ip.initial = material_parameter(base, ip.kind);
    result.parameters.push_back(ip);
  }
  auto index_of = [&](const std::string& name, const std::string& option) {
    const MaterialParameter p = parse_material_parameter(name, option);
    for (size_t j = 0; j < params.size(); ++j)
      if (params[j] == p) return j;
    throw InputError("", option, name, "not among the fitted parameters (--params)");
  };
  for (const auto& [name, value] : settings.initial) result.parameters[index_of(name, "--init")].initial = value;
  for (const ParameterBound& b : settings.bounds) {
    FLING_CHECK(b.lower >= 0 && b.upper > b.lower, "", "--bounds", b.name, "expected 0 <= lower < upper");
    IdentifiedParameter& ip = result.parameters[index_of(b.name, "--bounds")];
    ip.lower = b.lower;
    ip.upper = b.upper;
  }
  for (Eigen::Index j = 0; j < np; ++j) {
    const IdentifiedParameter& ip = result.parameters[static_cast<size_t>(j)];
    FLING_CHECK(ip.initial > 0 && std::isfinite(ip.initial), scene_path, ip.name, std::to_string(ip.initial),
                "the start value must be positive (parameters are fitted in log space); give --init ", ip.name, "=VALUE");
    FLING_CHECK(ip.initial >= ip.lower && ip.initial <= ip.upper, "", "--init", ip.name,
                "the start value lies outside the bounds");
    theta0[j] = ip.initial;
    lower[j] = ip.lower > 0 ? std::log(ip.lower) : -INFINITY;
    upper[j] = std::isfinite(ip.upper) ? std::log(ip.upper) : INFINITY;
  }

  for (const Marker& m : markers) result.marker_names.push_back(m.name);

  // r(φ) and ∂r/∂φ = ∂r/∂θ · diag(θ), every motion's rollout in parallel.
  std::vector<Evaluation> evals(motions.size());
  auto evaluate = [&](const VecX& phi, VecX& r, MatX& J) {
    const VecX theta = phi.array().exp();
    std::vector<char> ok(motions.size(), 0);
#pragma omp parallel for schedule(dynamic) if (motions.size() > 1)
    for (int k = 0; k < static_cast<int>(motions.size()); ++k)
      ok[k] = simulate_motion(motions[k], params, theta, settings.time_step, markers, true, evals[k]);
    for (char o : ok)
      if (!o) return false;
    Eigen::Index m = 0;
    for (const Evaluation& e : evals) m += e.r.size();
    r.resize(m);
    J.resize(m, np);
    m = 0;
    for (const Evaluation& e : evals) {
      r.segment(m, e.r.size()) = e.r;
      J.middleRows(m, e.r.size()) = e.J * theta.asDiagonal();
      m += e.r.size();
    }
    return true;
  };
  {
    VecX r;
    MatX J;
    if (!evaluate(theta0.array().log(), r, J)) {
      for (size_t k = 0; k < motions.size(); ++k)
        FLING_CHECK(evals[k].failure.empty(), motions[k].source.csv, "initial parameters", "",
                    "the simulation at the start values failed: ", evals[k].failure);
    }
    result.initial_cost = 0.5 * r.squaredNorm();
  }
  std::function<void(const LmIteration&, const VecX&)> on_iteration;
  if (settings.on_iteration)
    on_iteration = [&](const LmIteration& it, const VecX& phi) { settings.on_iteration(it, phi.array().exp()); };
  const LmResult lm = levenberg_marquardt(evaluate, theta0.array().log(), lower, upper, settings.lm, on_iteration);
  result.status = lm.status;
  result.iterations = lm.iterations;
  result.evaluations = lm.evaluations;
  result.cost = lm.cost;
  result.log = lm.log;
  result.residuals = static_cast<int>(lm.r.size());
  const VecX theta = lm.phi.array().exp();

  // Statistics: σ² = Σr²/(m − p), Cov(φ) = σ² (JᵀJ)⁻¹, Cov(θ) = diag(θ) Cov(φ) diag(θ).
  const Eigen::Index m = lm.r.size();
  result.sigma = m > np ? std::sqrt(lm.r.squaredNorm() / static_cast<double>(m - np)) : NAN;
  const MatX H = lm.J.transpose() * lm.J;
  const MatX covariance_phi = result.sigma * result.sigma * H.ldlt().solve(MatX::Identity(np, np));
  result.correlation.resize(np, np);
  for (Eigen::Index i = 0; i < np; ++i)
    for (Eigen::Index j = 0; j < np; ++j)
      result.correlation(i, j) = covariance_phi(i, j) / std::sqrt(covariance_phi(i, i) * covariance_phi(j, j));
  for (Eigen::Index j = 0; j < np; ++j) {
    IdentifiedParameter& ip = result.parameters[static_cast<size_t>(j)];
    ip.value = theta[j];
    ip.standard_error = theta[j] * std::sqrt(covariance_phi(j, j));
  }

  auto fit = [&](const Motion& motion) {
    Evaluation e;
    const bool ok = simulate_motion(motion, params, theta, settings.time_step, markers, false, e);
    return make_fit(motion, e, ok);
  };
  for (const Motion& motion : motions) result.fits.push_back(fit(motion));
  for (const Motion& motion : held_out) result.validations.push_back(fit(motion));
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::string identified_parameters_json(const IdentifyResult& r) {
  nlohmann::ordered_json j;
  for (const IdentifiedParameter& p : r.parameters) j["parameters"][p.name] = p.value;
  for (const IdentifiedParameter& p : r.parameters) j["standard_errors"][p.name] = p.standard_error;
  j["identified_by"] = "fling identify " + r.scene_file;
  j["data"] = nlohmann::json::array();
  for (const MotionFit& f : r.fits) j["data"].push_back(f.file);
  return j.dump(2) + "\n";
}

std::string identification_summary_json(const IdentifyResult& r) {
  nlohmann::ordered_json j;
  j["scene"] = r.scene_file;
  j["status"] = r.status;
  j["iterations"] = r.iterations;
  j["evaluations"] = r.evaluations;
  j["initial_cost"] = r.initial_cost;
  j["cost"] = r.cost;
  j["residuals"] = r.residuals;
  j["sigma"] = std::isfinite(r.sigma) ? nlohmann::ordered_json(r.sigma) : nlohmann::ordered_json(nullptr);
  j["seconds"] = r.seconds;
  for (const IdentifiedParameter& p : r.parameters)
    j["parameters"][p.name] = {{"value", p.value},  {"standard_error", p.standard_error}, {"initial", p.initial},
                               {"unit", p.unit},    {"lower", p.lower},
                               {"upper", std::isfinite(p.upper) ? nlohmann::ordered_json(p.upper) : nlohmann::ordered_json(nullptr)}};
  nlohmann::ordered_json corr = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < r.correlation.rows(); ++i) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (Eigen::Index k = 0; k < r.correlation.cols(); ++k) row.push_back(r.correlation(i, k));
    corr.push_back(row);
  }
  j["correlation"] = corr;
  auto fits = [&](const std::vector<MotionFit>& list) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const MotionFit& f : list) {
      nlohmann::ordered_json o = {{"file", f.file}, {"samples", f.samples}, {"observed", f.observed}};
      if (!f.failure.empty()) {
        o["failure"] = f.failure;
      } else {
        o["rms"] = f.rms;
        o["rms_distance"] = f.rms_distance;
        for (size_t m = 0; m < f.marker_rms.size(); ++m) o["marker_rms"][r.marker_names[m]] = f.marker_rms[m];
      }
      a.push_back(o);
    }
    return a;
  };
  j["fits"] = fits(r.fits);
  j["validation"] = fits(r.validations);
  nlohmann::ordered_json log = nlohmann::ordered_json::array();
  for (const LmIteration& it : r.log)
    log.push_back({{"iteration", it.iteration}, {"cost", it.cost}, {"lambda", it.lambda}, {"step", it.step}});
  j["log"] = log;
  return j.dump(2) + "\n";
}

std::string identification_plot_svg(const IdentifyResult& r) {
  const std::vector<const MotionFit*> panels = [&] {
    std::vector<const MotionFit*> p;
    for (const MotionFit& f : r.fits) p.push_back(&f);
    for (const MotionFit& f : r.validations) p.push_back(&f);
    return p;
  }();
  const double W = 900, ph = 180, gap = 40, left = 70, right = 20;
  const double H = gap + static_cast<double>(panels.size()) * 3 * (ph + gap);
  std::string svg;
  char b[512];
  std::snprintf(b, sizeof b,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" font-family=\"sans-serif\" "
                "font-size=\"12\">\n<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n", W, H);
  svg += b;
  const char* colors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                          "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  double y0 = gap;
  for (size_t p = 0; p < panels.size(); ++p) {
    const MotionFit& f = *panels[p];
    const bool validation = p >= r.fits.size();
    for (int c = 0; c < 3; ++c, y0 += ph + gap) {
      const VecX& t = f.data.times;
      double lo = INFINITY, hi = -INFINITY;
      for (Eigen::Index i = 0; i < f.data.values.rows(); ++i)
        for (Eigen::Index m = c; m < f.data.values.cols(); m += 3)
          if (!std::isnan(f.data.values(i, m))) lo = std::min(lo, f.data.values(i, m)), hi = std::max(hi, f.data.values(i, m));
      if (!(hi > lo)) hi = lo + 1e-3;
      const double t0 = t[0], t1 = std::max(t[t.size() - 1], t0 + 1e-9);
      auto X = [&](double v) { return left + (v - t0) / (t1 - t0) * (W - left - right); };
      auto Y = [&](double v) { return y0 + ph - (v - lo) / (hi - lo) * ph; };
      std::snprintf(b, sizeof b,
                    "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" stroke=\"#999\"/>\n"
                    "<text x=\"%.1f\" y=\"%.1f\">%s%s — %c (m), dots: data, lines: fit; RMS %.3g mm</text>\n"
                    "<text x=\"4\" y=\"%.1f\">%.4g</text><text x=\"4\" y=\"%.1f\">%.4g</text>\n",
                    left, y0, W - left - right, ph, left, y0 - 6, validation ? "validation: " : "",
                    detail::xml_escaped(std::filesystem::path(f.file).filename().string()).c_str(), "xyz"[c],
                    1e3 * f.rms, y0 + 10, hi, y0 + ph, lo);
      svg += b;
      for (Eigen::Index m = c; m < f.data.values.cols(); m += 3) {
        const char* color = colors[(m / 3) % 10];
        for (Eigen::Index i = 0; i < f.data.values.rows(); ++i)
          if (!std::isnan(f.data.values(i, m))) {
            std::snprintf(b, sizeof b, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"1.6\" fill=\"%s\" fill-opacity=\"0.5\"/>\n",
                          X(t[i]), Y(f.data.values(i, m)), color);
            svg += b;
          }
        if (f.simulated.rows() != t.size()) continue;
        svg += "<polyline fill=\"none\" stroke-width=\"1.2\" stroke=\"" + std::string(color) + "\" points=\"";
        for (Eigen::Index i = 0; i < t.size(); ++i) {
          std::snprintf(b, sizeof b, "%.1f,%.1f ", X(t[i]), Y(f.simulated(i, m)));
          svg += b;
        }
        svg += "\"/>\n";
      }
    }
  }
  svg += "</svg>\n";
  return svg;
}

MotionData capture_scene_motion(const Scene& scene, const std::vector<VecX>& states, const std::string& markers_csv,
                                double rate, double noise, unsigned long long seed) {
  const std::vector<Marker> markers = locate_markers(scene.mesh, read_markers_csv(markers_csv), markers_csv);
  return capture_motion(markers, states, scene.spec.time_step, rate, noise, seed);
}

std::vector<std::string> write_identification_folder(const std::string& dir, const IdentifyResult& r) {
  ensure_directory(dir);
  std::vector<std::string> written;
  auto put = [&](const std::string& name, const std::string& text) {
    write_text_file(path_in(dir, name), text);
    written.push_back(path_in(dir, name));
  };
  put("identified.json", identified_parameters_json(r));
  put("identification.json", identification_summary_json(r));
  put("fit.svg", identification_plot_svg(r));
  auto csvs = [&](const std::vector<MotionFit>& list, const std::string& prefix) {
    for (size_t k = 0; k < list.size(); ++k) {
      if (!list[k].failure.empty()) continue;
      MotionData sim = list[k].data;
      sim.values = list[k].simulated;
      put(prefix + std::to_string(k) + ".csv", format_motion_csv(sim));
    }
  };
  csvs(r.fits, "fit_");
  csvs(r.validations, "validate_");
  return written;
}

}  // namespace fling
