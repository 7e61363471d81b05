#pragma once
/// Parameters of the separating-hyperplane trajectory bookkeeping (Sec. 5.5); docs/dsht.md.

#include "core/config.hpp"
#include "planning/dsht/mutual_separation.hpp"

#include <string>

namespace mrnav::planning::dsht {

/// Team-wide parameters: every robot of a team must use the same values (the frame clock and
/// Omega are shared, Sec. 5.5.1).
struct DshtConfig {
  /// Detection rate of the shared frame clock [Hz], in (0, 1000] (Sec. 5.6.3: 30 Hz). Sample
  /// and stamp times are mapped to frame k = round(t * rate); both robots of a pair must sample
  /// the same frames.
  double detection_rate{30.0};
  /// Stored hyperplane runs per teammate (a run is one plane repeated over consecutive frames),
  /// in [2, 1000000] (not in the text, which stores unboundedly; 900 = 30 s at 30 Hz). At the
  /// bound the teammate's trajectory is reset and the robot holds (docs/dsht.md "Capacity").
  int capacity_per_teammate{900};
  /// Upper bound U on the time between successful plans of every robot [s], 0 = no bound (the
  /// text's experiments, Sec. 5.6.5: infinity); else > 0 and capacity_per_teammate must be at
  /// least ceil(U * detection_rate) + 2. With U, T_ij = max(T_ij, T~ - U) (Sec. 5.5.3).
  double max_success_interval{0.0};
  /// The shared Omega (Def. 9): kVoronoi for AsyncBVC (Sec. 5.6.2), kSvm for RLSS/DREAM.
  SeparatorKind separator{SeparatorKind::kSvm};

  template <class V>
  void visitFields(V& v) {
    v("detection_rate", detection_rate, "frame clock rate [Hz], in (0, 1000] (Sec. 5.6.3: 30)");
    v("capacity_per_teammate", capacity_per_teammate,
      "stored hyperplane runs per teammate, in [2, 1000000] (900)");
    v("max_success_interval", max_success_interval,
      "U, bound on the time between successful plans [s], 0 = none (Sec. 5.5.3)");
    v("separator", separator, "Omega: voronoi (AsyncBVC) or svm (RLSS, DREAM)");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

}  // namespace mrnav::planning::dsht
