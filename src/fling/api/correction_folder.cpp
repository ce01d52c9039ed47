// SPDX-License-Identifier: MIT
// The result folder of `fling correct`: every trial's plan, trials.csv, the miss-per-trial plot, the best trial.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "fling/api/correct_plan.hpp"
#include "fling/api/execution_json.hpp"
#include "fling/api/result_folder.hpp"
#include "fling/io/csv.hpp"
#include "fling/io/joint_trajectory_json.hpp"
#include "fling/io/output_file.hpp"

namespace fling {
namespace {

/// A log-scale plot of each position observation's measured miss per trial (rejected trials hollow).
std::string miss_plot_svg(const PlanCorrection& c) {
  const double W = 640, H = 400, L = 70, R = 20, T = 30, B = 50;
  std::vector<size_t> shown;
  for (size_t i = 0; i < c.observations.size(); ++i)
    if (c.observations[i].kind != "velocity") shown.push_back(i);
  double lo = 1e9, hi = 0;
  for (const CorrectionTrial& t : c.trials)
    for (size_t i : shown)
      if (i < t.measured_miss.size() && t.measured_miss[i] > 0) lo = std::min(lo, t.measured_miss[i]), hi = std::max(hi, t.measured_miss[i]);
  if (hi <= 0) lo = 1e-4, hi = 1e-2;
  const double e0 = std::floor(std::log10(lo)), e1 = std::max(e0 + 1, std::ceil(std::log10(hi)));
  const int last = std::max(1, static_cast<int>(c.trials.size()) - 1);
  const auto X = [&](int k) { return L + (W - L - R) * k / last; };
  const auto Y = [&](double v) { return T + (H - T - B) * (e1 - std::log10(std::max(v, 1e-30))) / (e1 - e0); };
  std::ostringstream s;
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H << "' font-family='sans-serif' font-size='12'>\n"
    << "<rect width='100%' height='100%' fill='white'/>\n";
  for (double e = e0; e <= e1; ++e)
    s << "<line x1='" << L << "' x2='" << W - R << "' y1='" << Y(std::pow(10, e)) << "' y2='" << Y(std::pow(10, e))
      << "' stroke='#ddd'/><text x='" << L - 6 << "' y='" << Y(std::pow(10, e)) + 4 << "' text-anchor='end'>1e" << e << " m</text>\n";
  for (int k = 0; k <= last; ++k)
    s << "<text x='" << X(k) << "' y='" << H - B + 18 << "' text-anchor='middle'>" << k << "</text>\n";
  s << "<text x='" << (L + W - R) / 2 << "' y='" << H - 10 << "' text-anchor='middle'>trial (0: open loop)</text>\n"
    << "<text x='" << L << "' y='18'>measured miss per trial</text>\n";
  const char* colors[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e"};
  for (size_t n = 0; n < shown.size(); ++n) {
    const size_t i = shown[n];
    const char* color = colors[n % 5];
    s << "<polyline fill='none' stroke='" << color << "' stroke-width='2' points='";
    for (const CorrectionTrial& t : c.trials)
      if (i < t.measured_miss.size()) s << X(t.trial) << "," << Y(t.measured_miss[i]) << " ";
    s << "'/>\n";
    for (const CorrectionTrial& t : c.trials)
      if (i < t.measured_miss.size())
        s << "<circle cx='" << X(t.trial) << "' cy='" << Y(t.measured_miss[i]) << "' r='4' stroke='" << color << "' fill='"
          << (t.accepted ? color : "white") << "'/>\n";
    s << "<text x='" << W - R - 4 << "' y='" << T + 14 + 16 * n << "' text-anchor='end' fill='" << color << "'>"
      << c.observations[i].name << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace

std::string write_correction_folder(const std::string& dir, const Scene& scene, const PlanCorrection& c) {
  begin_result_folder(dir);
  const CorrectionTrial& best = c.trials[c.best_trial];
  ResultFiles files = write_result_files(dir, *c.plant.scene, best.run.states, best.run.executed, "correct", {});
  for (const CorrectionTrial& t : c.trials) {
    const std::string sub = path_in(dir, "trial_" + std::to_string(t.trial));
    ensure_directory(sub);
    const JointTrajectory jt = plan_joint_trajectory(scene, t.controls);
    write_joint_trajectory_csv(path_in(sub, "controls.csv"), jt);
    write_ros_joint_trajectory_json(path_in(sub, "joint_trajectory.json"), jt, scene.robot->links.front());
  }
  const JointTrajectory plan = plan_joint_trajectory(scene, best.controls);
  write_joint_trajectory_csv(path_in(dir, "plan.csv"), plan);
  files.add("plan", path_in(dir, "plan.csv"));
  {
    OutputFile csv(path_in(dir, "trials.csv"));
    std::ostream& o = csv.stream();
    o << "trial,accepted,lambda,measured_objective";
    for (const TaskObservation& ob : c.observations)
      o << "," << ob.name << "_measured," << ob.name << "_true," << ob.name << "_predicted," << ob.name << "_expected";
    o << "\n";
    for (const CorrectionTrial& t : c.trials) {
      o << t.trial << "," << (t.accepted ? 1 : 0) << "," << t.lambda << "," << t.measured_objective;
      for (size_t i = 0; i < c.observations.size(); ++i) {
        const auto at = [&](const std::vector<double>& v) { return i < v.size() ? v[i] : NAN; };
        o << "," << at(t.measured_miss) << "," << at(t.true_miss) << "," << at(t.predicted_miss) << "," << at(t.expected_miss);
      }
      o << "\n";
    }
    csv.close();
  }
  files.add("trials", path_in(dir, "trials.csv"));
  write_text_file(path_in(dir, "miss_per_trial.svg"), miss_plot_svg(c));
  files.add("plot", path_in(dir, "miss_per_trial.svg"));
  const std::string summary = correction_summary_json(scene, c, &files);
  write_text_file(path_in(dir, "summary.json"), summary);
  return summary;
}

}  // namespace fling
