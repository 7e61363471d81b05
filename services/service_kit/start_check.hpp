#pragma once
/// The world's start handshake (docs/deploy.md, "Start-up"): which remote endpoints must be
/// matched before the world starts its clock, and whether they are.

#include "service_kit/stack_config.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace mrnav::service_kit {

/// One of the world's endpoints and the remote endpoints it must have matched before t = 0.
struct StartCheck {
  std::string topic;          ///< the DDS topic
  std::string remote;         ///< what the remote endpoints are, e.g. "readers (8 medium_horizon_planner)"
  std::int32_t expected{0};   ///< remote endpoints the run has, >= 0
  std::int32_t matched{0};    ///< remote endpoints matched now (publication/subscription-matched count)
  [[nodiscard]] bool ready() const { return matched >= expected; }
};

/// The readers of the world's teammate shapes and states (the DSHT detection frames, Sec. 5.6.2)
/// that a run has, `matched` filled with `matched`: one per robot (`robots`) for every module of
/// robotModules(config) that reads the topic (medium_horizon_planner, safe_controller), plus
/// `recorders` (each recorder reads every topic). A DSHT planner that misses the t = 0 frame
/// starts with a gap no signal can release when its teammates missed it too (docs/dsht.md, "A
/// hold nobody can release"), so the world waits for all of them. DDS matching counts readers
/// per topic and does not say whose they are, so the check is a count: a surplus reader (a probe,
/// a second recorder) can stand in for a missing one.
[[nodiscard]] StartCheck teammateReaders(const StackScenario& config, std::size_t robots, int recorders,
                                         std::int32_t matched);

/// The checks that are not ready, one "topic: matched of expected remote" each, joined by "; ";
/// empty when every check is ready.
[[nodiscard]] std::string missingEndpoints(const std::vector<StartCheck>& checks);

}  // namespace mrnav::service_kit
