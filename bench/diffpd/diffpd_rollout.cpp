// SPDX-License-Identifier: MIT
// Issue #25's side-by-side figure: DiffPD's C++ core (Du et al., "DiffPD", TOG 2022; public source
// github.com/mit-gfx/diff_pd_public, built outside this repository) on fling's benchmark bar
// (bench/bar_fixture.hpp): the same tet mesh (box_mesh's Kuhn split), the same neo-Hookean material
// (DiffPD's "neohookean" is Eq. 1 with λ = κ), the same total mass and gravity, implicit Euler (BDF1) with
// h = 25 ms for 40 steps, and the x = 0 end following the fixture's anchor path. Times DiffPD's forward
// pass (40 Forward calls) and backward pass (40 Backward calls, the gradient of the sum of the final
// coordinates) in process CPU seconds (getrusage: every thread) and wall seconds.
//
// Where DiffPD cannot do what fling does, the closest it allows:
//  * the clamped nodes are Dirichlet dofs set to the anchor path at each step (DiffPD has no coupling
//    energy; fling couples them to the anchors with a 10⁴ N/m spring);
//  * every node has the same mass (DiffPD's Newton uses one mass, element volume × density): the density is
//    scaled so that the total mass equals fling's (fling lumps the tets' masses, corner nodes lighter);
//  * convergence is DiffPD's own test ‖g_free‖ ≤ rel_tol·‖M/h² rhs‖ + abs_tol, with rel_tol = 0 and
//    abs_tol = tol · W, W = 9.81 m/s² · total mass, the bar's weight (the "10⁻⁵ of the weight").
//    fling converges to 10⁻⁹ f_ref, f_ref = 9.81 m/s² · ‖m‖₂, W/f_ref = √#nodes; DiffPD's line search stalls
//    long before that (at 1025 nodes 1.76·10⁻⁶ N ≈ 10⁻⁵ f_ref). Newton starts from the last position (fling
//    and the reference solver: from an extrapolation).
//
//   diffpd_rollout NX NY NZ [--reps N] [--tol T] [--threads N] [--method newton_cholesky] [--count]
//                           [--check]
//     --count   one more, untimed, forward pass with DiffPD's verbose output captured: Newton and
//               line-search iterations per step
//     --verbose N  DiffPD's own verbose level (1: iterations, 2: residuals and line search)
//     --check   also roll fling out on its bar (default options) and print both tip trajectories' gap
// Prints one line per repetition and a final "RESULT key=value ..." line (medians) for bench/run.sh.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "bar_fixture.hpp"
#include "fling/sim/bdf.hpp"
#include "fling/sim/rollout.hpp"
#include "fling/sim/step_model.hpp"

// DiffPD's headers (global namespace: Deformable, TetDeformable, VectorXr, ...).
#include "fem/tet_deformable.h"

namespace {

double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Timing {
  double cpu = 0.0, wall = 0.0;
};

template <class F>
Timing timed(F&& f) {
  const double c0 = process_cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return {process_cpu_seconds() - c0, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()};
}

struct Problem {
  fling::bench::ClampedBar bar;
  std::vector<fling::VecX> path;  // anchors of steps 0 … 39
  TetDeformable deformable;
  VectorXr q0, v0, f_ext, act;
  double f_ref = 0.0, weight = 0.0;

  explicit Problem(fling::bench::BarSize size)
      : bar(size), path(bar.anchor_path(fling::bench::kRolloutSteps, fling::bench::kTimeStep)) {
    const fling::TetMesh& mesh = bar.mesh;
    const int n = mesh.num_nodes(), t = static_cast<int>(mesh.tets.rows());
    Eigen::Matrix<real, 3, -1> vertices = mesh.rest.transpose();
    Eigen::Matrix<int, 4, -1> elements = mesh.tets.transpose().cast<int>();
    // Equal volumes (Kuhn split of equal boxes): DiffPD's per-node mass is element volume × density.
    const double box_volume = 1.6 * 0.1 * 0.1, density = 34.722, mu = 21149, kappa = 98696;
    const double node_mass = density * box_volume / n;
    const double element_volume = box_volume / t;
    const double youngs = mu * (3 * kappa + 2 * mu) / (kappa + mu), poisson = kappa / (2 * (kappa + mu));
    deformable.Initialize(vertices, elements, node_mass / element_volume, "neohookean", youngs, poisson);
    const double mass_check = deformable.element_volume() * deformable.density();
    if (std::abs(mass_check - node_mass) > 1e-12 * node_mass) {
      std::fprintf(stderr, "unexpected DiffPD node mass %.17g vs %.17g\n", mass_check, node_mass);
      std::exit(1);
    }
    q0 = Eigen::Map<const VectorXr>(vertices.data(), 3 * n);
    v0 = VectorXr::Zero(3 * n);
    act = VectorXr::Zero(0);
    f_ext = VectorXr::Zero(3 * n);
    for (int i = 0; i < n; ++i) f_ext(3 * i + 2) = -9.81 * node_mass;
    f_ref = 9.81 * node_mass * std::sqrt(static_cast<double>(n));  // 9.81 · ‖m‖₂
    weight = 9.81 * node_mass * n;
  }

  void set_anchors(int step) {
    for (size_t j = 0; j < bar.clamped.size(); ++j)
      for (int d = 0; d < 3; ++d) deformable.SetDirichletBoundaryCondition(3 * bar.clamped[j] + d, path[step](3 * j + d));
  }
};

struct Rollout {
  std::vector<VectorXr> q, v;
  std::vector<std::vector<int>> contact;
};

Rollout forward(Problem& p, const std::string& method, const std::map<std::string, real>& options) {
  const int steps = fling::bench::kRolloutSteps;
  Rollout r;
  r.q.assign(steps + 1, VectorXr());
  r.v.assign(steps + 1, VectorXr());
  r.contact.assign(steps, {});
  r.q[0] = p.q0;
  r.v[0] = p.v0;
  for (int i = 0; i < steps; ++i) {
    p.set_anchors(i);
    p.deformable.Forward(method, r.q[i], r.v[i], p.act, p.f_ext, fling::bench::kTimeStep, options, r.q[i + 1], r.v[i + 1],
                         r.contact[i]);
  }
  return r;
}

// dL/dq0 and dL/dv0 of L = Σ q_40 (sum of the final coordinates).
double backward(Problem& p, const Rollout& r, const std::string& method, const std::map<std::string, real>& options) {
  const int steps = fling::bench::kRolloutSteps;
  VectorXr dl_dq = VectorXr::Ones(p.q0.size()), dl_dv = VectorXr::Zero(p.q0.size());
  for (int i = steps - 1; i >= 0; --i) {
    p.set_anchors(i);
    VectorXr dq, dv, da, df, dw, dact, dstate;
    p.deformable.Backward(method, r.q[i], r.v[i], p.act, p.f_ext, fling::bench::kTimeStep, r.q[i + 1], r.v[i + 1],
                          r.contact[i], dl_dq, dl_dv, options, dq, dv, da, df, dw, dact, dstate);
    dl_dq = dq;
    dl_dv = dv;
  }
  return dl_dq.sum() + dl_dv.sum();
}

int count_occurrences(const std::string& text, const std::string& word) {
  int n = 0;
  for (size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + word.size())) ++n;
  return n;
}

int usage() {
  std::fprintf(stderr,
               "usage: diffpd_rollout NX NY NZ [--reps N] [--tol T] [--threads N] [--method M] [--count] [--check] [--verbose N]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) return usage();
  const fling::bench::BarSize size{std::atoi(argv[1]), std::atoi(argv[2]), std::atoi(argv[3])};
  int reps = 1, threads = 1;
  double tol = 1e-5;
  std::string method = "newton_cholesky";
  bool count = false, check = false;
  int verbose = 0;
  for (int a = 4; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--reps" && a + 1 < argc) reps = std::atoi(argv[++a]);
    else if (arg == "--tol" && a + 1 < argc) tol = std::atof(argv[++a]);
    else if (arg == "--threads" && a + 1 < argc) threads = std::atoi(argv[++a]);
    else if (arg == "--method" && a + 1 < argc) method = argv[++a];
    else if (arg == "--count") count = true;
    else if (arg == "--verbose" && a + 1 < argc) verbose = std::atoi(argv[++a]);
    else if (arg == "--check") check = true;
    else return usage();
  }
  if (size.nx < 2 || size.ny < 2 || size.nz < 2 || reps < 1 || threads < 1 || !(tol > 0)) return usage();

  Problem p(size);
  std::map<std::string, real> options{{"max_newton_iter", 500}, {"max_ls_iter", 40},     {"abs_tol", tol * p.weight},
                                      {"rel_tol", 0.0},         {"verbose", verbose},          {"thread_ct", threads}};
  std::printf("DiffPD %s on the bar %s: %d tets, BDF1 h = %g s, %d steps, abs_tol = %g weight = %.3e N "
              "(%.2e f_ref), thread_ct %d\n",
              method.c_str(), size.label().c_str(), static_cast<int>(p.bar.mesh.tets.rows()), fling::bench::kTimeStep,
              fling::bench::kRolloutSteps, tol, tol * p.weight, tol * p.weight / p.f_ref, threads);
  std::vector<double> fcpu, fwall, bcpu, bwall;
  Rollout r;
  double grad_sum = 0.0;
  try {
    for (int k = 0; k < reps; ++k) {
      const Timing f = timed([&] { r = forward(p, method, options); });
      const Timing b = timed([&] { grad_sum = backward(p, r, method, options); });
      std::printf("rep %d: forward %.4f CPU s (%.4f wall), backward %.4f CPU s (%.4f wall)\n", k, f.cpu, f.wall, b.cpu,
                  b.wall);
      std::fflush(stdout);
      fcpu.push_back(f.cpu), fwall.push_back(f.wall), bcpu.push_back(b.cpu), bwall.push_back(b.wall);
    }
  } catch (const std::exception& e) {
    std::printf("RESULT nodes=%d status=failed what=\"%s\"\n", size.nodes(), e.what());
    return 1;
  }
  const int n = size.nodes(), tip = size.nx - 1;  // node (nx−1, 0, 0): the far end's corner
  std::printf("final tip corner: %.9f %.9f %.9f; d(sum q_40)/d(q0, v0) summed: %.9g\n", r.q.back()(3 * tip),
              r.q.back()(3 * tip + 1), r.q.back()(3 * tip + 2), grad_sum);

  double its_per_step = -1, ls_per_step = -1;
  if (count) {
    options["verbose"] = 1;
    std::ostringstream captured;
    std::streambuf* const old = std::cout.rdbuf(captured.rdbuf());
    forward(p, method, options);
    std::cout.rdbuf(old);
    its_per_step = count_occurrences(captured.str(), "Newton's iteration") / double(fling::bench::kRolloutSteps);
    ls_per_step = count_occurrences(captured.str(), "Line search iteration") / double(fling::bench::kRolloutSteps);
    std::printf("Newton iterations per step %.3f, line-search halvings per step %.3f\n", its_per_step, ls_per_step);
  }
  if (check) {  // fling on its own bar, default options: how far apart the two models' tips end up
    const fling::StepModel model(p.bar.system, fling::BdfScheme::bdf1(), fling::bench::kTimeStep);
    const fling::Trajectory traj = fling::rollout(model, fling::history_at_rest(p.bar.x0, model.scheme()), p.path);
    if (!traj.ok()) {
      std::printf("fling rollout failed\n");
    } else {
      double gap = 0.0;
      for (int i = 1; i <= fling::bench::kRolloutSteps; ++i)
        gap = std::max(gap, (traj.states[i].segment<3>(3 * tip) - r.q[i].segment<3>(3 * tip)).norm());
      const fling::VecX& xf = traj.states.back();
      std::printf("fling final tip corner: %.9f %.9f %.9f; largest tip gap over the steps %.3e m\n", xf(3 * tip),
                  xf(3 * tip + 1), xf(3 * tip + 2), gap);
    }
    // The same with DiffPD's equal node masses and clamp springs 10⁴ times stiffer (towards Dirichlet dofs):
    // the gap left is what the two differences make.
    fling::MechanicalSystem equal = p.bar.system;
    equal.node_mass.setConstant(equal.node_mass.sum() / equal.node_mass.size());
    std::vector<fling::Coupling> stiff;
    for (size_t j = 0; j < p.bar.clamped.size(); ++j) stiff.push_back({p.bar.clamped[j], static_cast<int>(j), 1e8});
    for (auto& term : equal.terms) {  // the fixture's gravity holds the lumped masses
      if (std::dynamic_pointer_cast<const fling::GravityEnergy>(term))
        term = std::make_shared<fling::GravityEnergy>(equal.node_mass, fling::Vec3(0, 0, -9.81));
      if (std::dynamic_pointer_cast<const fling::CouplingEnergy>(term)) term = std::make_shared<fling::CouplingEnergy>(stiff);
    }
    const fling::StepModel equal_model(equal, fling::BdfScheme::bdf1(), fling::bench::kTimeStep);
    const fling::Trajectory equal_traj =
        fling::rollout(equal_model, fling::history_at_rest(p.bar.x0, equal_model.scheme()), p.path);
    if (equal_traj.ok()) {
      double gap = 0.0;
      for (int i = 1; i <= fling::bench::kRolloutSteps; ++i)
        gap = std::max(gap, (equal_traj.states[i].segment<3>(3 * tip) - r.q[i].segment<3>(3 * tip)).norm());
      std::printf("fling with equal node masses and 1e8 N/m clamps: largest tip gap over the steps %.3e m\n", gap);
    }
  }
  std::printf("RESULT nodes=%d status=ok threads=%d tol=%g forward_cpu_s=%.6g forward_s=%.6g backward_cpu_s=%.6g "
              "backward_s=%.6g total_cpu_s=%.6g newton_its_per_step=%.4g\n",
              n, threads, tol, median(fcpu), median(fwall), median(bcpu), median(bwall),
              median(fcpu) + median(bcpu), its_per_step);
  return 0;
}
