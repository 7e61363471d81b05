#pragma once
/// eBVC: the extended buffered Voronoi cell MPC baseline of Sec. 4.6.3.1.

#include "core/config.hpp"
#include "planning/planner.hpp"
#include "qp/qp.hpp"

namespace mrnav::planning::bvc {

/// Parameters of the eBVC baseline (Sec. 4.6.3.1) with the dissertation's values as defaults.
struct EbvcConfig {
  // Fields are added by the eBVC implementation; each with a default and a `///` comment.
  qp::SolverSettings qp;  ///< MPC solver

  template <class V>
  void visitFields(V& v);
  void validate(core::Violations& out, const std::string& path) const;
};

/// eBVC behind the common Planner interface.
class EbvcPlanner final : public Planner {
 public:
  EbvcPlanner(RobotTask task, EbvcConfig config);
  ~EbvcPlanner() override;
  [[nodiscard]] const char* name() const override { return "ebvc"; }
  [[nodiscard]] const EbvcConfig& config() const { return config_; }

 private:
  PlanResult doPlan(const Snapshot& snapshot, const core::StopCondition& stop) override;
  EbvcConfig config_;
};

}  // namespace mrnav::planning::bvc
