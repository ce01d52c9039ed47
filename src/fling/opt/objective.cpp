// SPDX-License-Identifier: MIT
#include "fling/opt/objective.hpp"

#include <algorithm>
#include <cassert>

namespace fling {

void Objective::add(std::string name, std::shared_ptr<const ObjectiveTerm> term) {
  assert(term != nullptr);
  terms_.push_back({std::move(name), std::move(term)});
}

double Objective::value(const TrajectoryRef& t) const {
  double sum = 0.0;
  for (const Entry& e : terms_) sum += e.term->value(t);
  return sum;
}

std::vector<std::pair<std::string, double>> Objective::values_by_name(const TrajectoryRef& t) const {
  std::vector<std::pair<std::string, double>> out;
  for (const Entry& e : terms_) {
    const auto it = std::find_if(out.begin(), out.end(), [&](const auto& p) { return p.first == e.name; });
    const double v = e.term->value(t);
    if (it == out.end()) out.emplace_back(e.name, v);
    else it->second += v;
  }
  return out;
}

int Objective::max_state_step() const {
  int k = -1;
  for (const Entry& e : terms_) {
    const Stencil s = e.term->stencil();
    if (!s.states.empty()) k = std::max(k, s.states.back());
  }
  return k;
}

int Objective::max_control_step() const {
  int k = -1;
  for (const Entry& e : terms_) {
    const Stencil s = e.term->stencil();
    if (!s.controls.empty()) k = std::max(k, s.controls.back());
  }
  return k;
}

}  // namespace fling
