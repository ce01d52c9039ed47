// SPDX-License-Identifier: MIT
// `fling identify`: the command-line shell over fling::identify_scene and write_identification_folder.
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "fling/api/identify_scene.hpp"
#include "fling/core/error.hpp"

namespace fling::cli {
namespace {

struct IdentifyArgs {
  std::string scene, markers, params, out = "out/identify";
  std::vector<std::string> data, validate, init, bounds;
  std::string controls;
  double time_step = 0;
  int max_iterations = 50;
  bool quiet = false;
};

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> out;
  std::string item;
  std::stringstream in(text);
  while (std::getline(in, item, separator))
    if (!item.empty()) out.push_back(item);
  return out;
}

/// "FILE" or "FILE@SCENE".
MotionSource motion_source(const std::string& text) {
  const auto at = text.rfind('@');
  if (at == std::string::npos) return {text, "", ""};
  return {text.substr(0, at), text.substr(at + 1), ""};
}

double number(const std::string& text, const std::string& option) {
  try {
    size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size()) return v;
  } catch (const std::exception&) {
  }
  throw InputError("", option, text, "not a number");
}

void run_identify(const IdentifyArgs& a) {
  IdentifySettings s;
  s.params = split(a.params, ',');
  s.markers_csv = a.markers;
  for (const std::string& d : a.data) s.data.push_back(motion_source(d));
  for (const std::string& d : a.validate) s.validate.push_back(motion_source(d));
  for (auto* list : {&s.data, &s.validate})
    for (MotionSource& m : *list) m.controls = a.controls;
  for (const std::string& item : a.init) {
    for (const std::string& pair : split(item, ',')) {
      const auto eq = pair.find('=');
      FLING_CHECK(eq != std::string::npos, "", "--init", pair, "expected NAME=VALUE");
      s.initial.emplace_back(pair.substr(0, eq), number(pair.substr(eq + 1), "--init"));
    }
  }
  for (const std::string& item : a.bounds) {
    const auto eq = item.find('='), colon = item.find(':');
    FLING_CHECK(eq != std::string::npos && colon != std::string::npos && colon > eq, "", "--bounds", item,
                "expected NAME=LOWER:UPPER (either may be empty)");
    ParameterBound b;
    b.name = item.substr(0, eq);
    const std::string lo = item.substr(eq + 1, colon - eq - 1), hi = item.substr(colon + 1);
    if (!lo.empty()) b.lower = number(lo, "--bounds");
    if (!hi.empty()) b.upper = number(hi, "--bounds");
    s.bounds.push_back(b);
  }
  s.time_step = a.time_step;
  s.lm.max_iterations = a.max_iterations;
  if (!a.quiet)
    s.on_iteration = [](const LmIteration& it, const VecX& theta) {
      std::fprintf(stderr, "  iteration %3d  cost %.6e  lambda %.1e  step %.2e  theta", it.iteration, it.cost, it.lambda,
                   it.step);
      for (Eigen::Index j = 0; j < theta.size(); ++j) std::fprintf(stderr, " %.6g", theta[j]);
      std::fprintf(stderr, "\n");
    };
  const IdentifyResult r = identify_scene(a.scene, s);
  write_identification_folder(a.out, r);
  std::printf("%s: %s after %d iterations (%d rollouts of %zu motion(s), %.1f s); residual sigma %.3g mm over %d values\n",
              a.scene.c_str(), r.status.c_str(), r.iterations, r.evaluations, r.fits.size(), r.seconds, 1e3 * r.sigma,
              r.residuals);
  std::printf("%-14s %14s %14s %12s %14s\n", "parameter", "value", "std. error", "rel. error", "start");
  for (const IdentifiedParameter& p : r.parameters)
    std::printf("%-14s %14.6g %14.3g %11.3g%% %14.6g  %s\n", p.name.c_str(), p.value, p.standard_error,
                100 * p.standard_error / p.value, p.initial, p.unit.c_str());
  if (r.parameters.size() > 1) {
    std::printf("correlations:\n");
    for (Eigen::Index i = 0; i < r.correlation.rows(); ++i) {
      std::printf("  %-14s", r.parameters[static_cast<size_t>(i)].name.c_str());
      for (Eigen::Index j = 0; j < r.correlation.cols(); ++j) std::printf(" %6.3f", r.correlation(i, j));
      std::printf("\n");
    }
  }
  auto report = [&](const std::vector<MotionFit>& fits, const char* what) {
    for (const MotionFit& f : fits) {
      if (!f.failure.empty()) {
        std::printf("%s %s: simulation failed: %s\n", what, f.file.c_str(), f.failure.c_str());
        set_exit_code(1);
        continue;
      }
      std::printf("%s %s: RMS %.3f mm per coordinate (%.3f mm as distance), %d of %d values; per marker:", what,
                  f.file.c_str(), 1e3 * f.rms, 1e3 * f.rms_distance, f.observed, f.samples * 3 * static_cast<int>(f.marker_rms.size()));
      for (size_t m = 0; m < f.marker_rms.size(); ++m) std::printf(" %s %.3f", r.marker_names[m].c_str(), 1e3 * f.marker_rms[m]);
      std::printf("\n");
    }
  };
  report(r.fits, "fit");
  report(r.validations, "validation");
  std::printf("results in %s/ (identified.json: use it with \"material_override\" in a scene; identification.json, fit.svg)\n",
              a.out.c_str());
  if (!r.converged()) set_exit_code(1);
}

}  // namespace

void add_identify(CLI::App& app) {
  auto a = std::make_shared<IdentifyArgs>();
  CLI::App* cmd = app.add_subcommand("identify", "Fit material parameters to motion-capture data (docs/identification.md)");
  cmd->add_option("scene", a->scene, "scene file (.json)")->required();
  cmd->add_option("--data", a->data, "motion file to fit (.csv or .c3d), FILE or FILE@SCENE (its own scene); repeat to fit jointly")->required();
  cmd->add_option("--validate", a->validate, "held-out motion file (.csv or .c3d), FILE or FILE@SCENE: RMS only");
  cmd->add_option("--controls", a->controls,
                  "the robot's joint trajectory CSV that drove the motions (e.g. a plan's controls.csv; default: the scene's)");
  cmd->add_option("--markers", a->markers, "markers CSV (name,x,y,z in the rest configuration, or name,node)")->required();
  cmd->add_option("--params", a->params, "parameters to fit, comma-separated: density, shear_modulus (mu), bulk_modulus "
                                         "(kappa), damping, viscosity, coupling, cable")->required();
  cmd->add_option("--init", a->init, "start values NAME=VALUE[,NAME=VALUE] (default: the scene's)");
  cmd->add_option("--bounds", a->bounds, "NAME=LOWER:UPPER (either may be empty); repeat per parameter");
  cmd->add_option("--time-step", a->time_step, "h of the fit's rollouts (default: the scene's)")->check(CLI::PositiveNumber);
  cmd->add_option("--max-iterations", a->max_iterations, "Levenberg-Marquardt iterations")->capture_default_str();
  cmd->add_option("--out,-o", a->out, "output folder")->capture_default_str();
  cmd->add_flag("--quiet,-q", a->quiet, "no progress output");
  cmd->callback([a] { run_identify(*a); });
}

}  // namespace fling::cli
