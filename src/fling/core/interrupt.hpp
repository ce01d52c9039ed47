// SPDX-License-Identifier: MIT
#pragma once
/// A process-wide request to stop long work early and keep what it has (Ctrl-C in `fling solve`): the
/// solvers look at it between iterations and return their best iterate with status `interrupted`.
/// Async-signal-safe: a signal handler may call request_stop().
namespace fling {

void request_stop() noexcept;
bool stop_requested() noexcept;
void clear_stop_request() noexcept;

}  // namespace fling
