#pragma once
/// Internal factory functions of the qp backends; include only from common/qp sources.

#include "qp/qp.hpp"

#include <memory>

namespace mrnav::qp::detail {

/// ALGLIB minqp backend for kAlglibSparseIpm, kAlglibDenseIpm and kAlglibDenseAul.
[[nodiscard]] std::unique_ptr<Solver> makeAlglibSolver(const SolverSettings& settings);
/// Project-owned sparse primal-dual interior point backend (kMrnavIpm).
[[nodiscard]] std::unique_ptr<Solver> makeMrnavIpmSolver(const SolverSettings& settings);

}  // namespace mrnav::qp::detail
