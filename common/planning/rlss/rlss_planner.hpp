#pragma once
/// RLSS: real-time, local, synchronous, static-obstacle-aware multi-robot planning (Ch. 4).

#include "core/config.hpp"
#include "planning/planner.hpp"
#include "qp/qp.hpp"

#include <memory>

namespace mrnav::planning::rlss {

/// Every parameter of Sec. 4.6 with the dissertation's value as the default.
struct RlssConfig {
  // Fields are added by the RLSS implementation; each with a default and a `///` comment.
  qp::SolverSettings qp;  ///< trajectory optimisation solver

  template <class V>
  void visitFields(V& v);
  void validate(core::Violations& out, const std::string& path) const;
};

/// RLSS behind the common Planner interface (goal selection, discrete planning, trajectory
/// optimisation, temporal rescaling; Fig. 4.2).
class RlssPlanner final : public Planner {
 public:
  RlssPlanner(RobotTask task, RlssConfig config);
  ~RlssPlanner() override;
  [[nodiscard]] const char* name() const override { return "rlss"; }
  [[nodiscard]] const RlssConfig& config() const { return config_; }

 private:
  PlanResult doPlan(const Snapshot& snapshot, const core::StopCondition& stop) override;
  RlssConfig config_;
};

}  // namespace mrnav::planning::rlss
