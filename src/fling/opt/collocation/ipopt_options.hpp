// SPDX-License-Identifier: MIT
#pragma once
/// Setting Ipopt options from text, typed by Ipopt's own registry (number, integer or string), with errors
/// that name where the option came from. Internal to the fling_ipopt target (includes Ipopt's headers).
#include <IpIpoptApplication.hpp>
#include <vector>

#include "fling/opt/collocation/ipopt_solver.hpp"

namespace fling::ipopt_detail {

/// Sets `option` on `app`; throws InputError(file, field, value) when Ipopt does not know the name, the
/// value does not parse as the option's type, or Ipopt rejects it (range, allowed strings).
void set_option(Ipopt::IpoptApplication& app, const IpoptOption& option);

}  // namespace fling::ipopt_detail
