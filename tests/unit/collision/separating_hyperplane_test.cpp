#include "collision/separating_hyperplane.hpp"

#include "collision/intersection.hpp"
#include "reference.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <thread>
#include <vector>

namespace mrnav::collision {
namespace {

using geometry::AlignedBox;
using geometry::ConvexPolytope;
using geometry::Hyperplane;
using test::SceneGenerator;
using test::SweptBox;

// Reference QP solvers: the qp library's default backend at a tight tolerance first, the other
// backends when it does not report optimal.
class ReferenceSolvers {
 public:
  ReferenceSolvers() {
    std::vector<qp::Backend> backends{qp::SolverSettings().backend};
    for (const qp::Backend backend :
         {qp::Backend::kMrnavIpm, qp::Backend::kAlglibSparseIpm, qp::Backend::kAlglibDenseAul}) {
      if (backend != backends.front()) {
        backends.push_back(backend);
      }
    }
    for (const qp::Backend backend : backends) {
      qp::SolverSettings settings;
      settings.backend = backend;
      settings.tolerance = 1e-10;
      settings.feasibility_tolerance = 1e-8;
      owned_.push_back(qp::makeSolver(settings));
      solvers_.push_back(owned_.back().get());
    }
  }
  [[nodiscard]] const std::vector<const qp::Solver*>& solvers() const { return solvers_; }

 private:
  std::vector<std::unique_ptr<qp::Solver>> owned_;
  std::vector<const qp::Solver*> solvers_;
};

Points toPoints(const AlignedBox& box) {
  const auto corners = box.vertices();
  return Points(corners.begin(), corners.end());
}

// Every point of `a` on the negative side and of `b` on the positive side, within `slack`.
void expectSeparates(const Hyperplane& plane, const Points& a, const Points& b, double slack) {
  for (const Vector3& p : a) {
    EXPECT_LE(plane.signedDistance(p), slack);
  }
  for (const Vector3& p : b) {
    EXPECT_GE(plane.signedDistance(p), -slack);
  }
}

// Compares an SVM result with the QP reference; returns the larger of the two deviations.
double compareWithQp(const Points& a, const Points& b, const ReferenceSolvers& reference_solvers,
                     int& solved, int& solved_by_default) {
  const Separation s = svm(a, b);
  EXPECT_EQ(s.status, SeparationStatus::kSeparated);
  std::size_t used = 0;
  const auto reference = test::solveSvmQp(a, b, reference_solvers.solvers(), &used);
  if (!reference) {
    return 0.0;
  }
  ++solved;
  solved_by_default += used == 0 ? 1 : 0;
  const double normal_error = (s.plane.normal() - reference->normal).norm();
  const double offset_error = std::abs(s.plane.offset() - reference->offset);
  EXPECT_LT(normal_error, 1e-6);
  EXPECT_LT(offset_error, 1e-6);
  // The QP margin 2 / |n| is the distance between the hulls.
  EXPECT_NEAR(s.margin, (s.closest_b - s.closest_a).norm(), 1e-12);
  expectSeparates(s.plane, a, b, 1e-9);
  return std::max(normal_error, offset_error);
}

TEST(Svm, MatchesQpOnRandomBoxVsSweptBox) {
  SceneGenerator gen(11);
  const ReferenceSolvers solvers;
  int solved = 0;
  int solved_by_default = 0;
  double worst = 0.0;
  int pairs = 0;
  while (pairs < 1200) {
    const AlignedBox robot = gen.box(gen.uniformVector(-5.0, 5.0), 0.1, 0.5);
    const SweptBox swept =
        gen.sweptBox(robot.center() + gen.uniform(0.1, 1.5) * gen.unitVector(), 0.1, 0.5, 0.3, 1.5);
    if (test::sweptBoxDistance(swept, robot) < 1e-3) {
      continue;
    }
    ++pairs;
    worst = std::max(worst,
                     compareWithQp(toPoints(robot), swept.polytope().vertices(), solvers, solved,
                                   solved_by_default));
  }
  EXPECT_GE(solved, 1195);
  std::ostringstream text;
  text << std::scientific << worst;
  RecordProperty("worst_deviation", text.str());
  RecordProperty("qp_solved", solved);
  RecordProperty("qp_solved_by_default_backend", solved_by_default);
}

TEST(Svm, MatchesQpOnRandomPointClouds) {
  SceneGenerator gen(12);
  const ReferenceSolvers solvers;
  int solved = 0;
  int solved_by_default = 0;
  double worst = 0.0;
  for (int pair = 0; pair < 1200; ++pair) {
    const double ra = gen.uniform(0.1, 1.0);
    const double rb = gen.uniform(0.1, 1.0);
    const Vector3 ca = gen.uniformVector(-3.0, 3.0);
    const Vector3 cb = ca + (ra + rb + gen.uniform(0.01, 1.0)) * gen.unitVector();
    const Points a = gen.cloud(ca, ra, gen.uniformInt(3, 20));
    const Points b = gen.cloud(cb, rb, gen.uniformInt(3, 20));
    worst = std::max(worst, compareWithQp(a, b, solvers, solved, solved_by_default));
  }
  EXPECT_GE(solved, 1195);
  std::ostringstream text;
  text << std::scientific << worst;
  RecordProperty("worst_deviation", text.str());
  RecordProperty("qp_solved", solved);
  RecordProperty("qp_solved_by_default_backend", solved_by_default);
}

TEST(Svm, DistanceMatchesBruteForceFeaturePairs) {
  SceneGenerator gen(13);
  for (int pair = 0; pair < 300; ++pair) {
    const double ra = gen.uniform(0.1, 1.0);
    const double rb = gen.uniform(0.1, 1.0);
    const Vector3 ca = gen.uniformVector(-3.0, 3.0);
    const Vector3 cb = ca + (ra + rb + gen.uniform(1e-6, 0.5)) * gen.unitVector();
    const Points a = gen.cloud(ca, ra, gen.uniformInt(1, 12));
    const Points b = gen.cloud(cb, rb, gen.uniformInt(1, 12));
    const Separation s = svm(a, b);
    ASSERT_EQ(s.status, SeparationStatus::kSeparated);
    EXPECT_NEAR(s.margin, test::bruteForceDistance(a, b), 1e-12);
    // The closest points are in the hulls: no direction sees them beyond the support.
    for (int k = 0; k < 20; ++k) {
      const Vector3 u = gen.unitVector();
      const auto support = [&u](const Points& p) {
        double best = -std::numeric_limits<double>::infinity();
        for (const Vector3& x : p) {
          best = std::max(best, u.dot(x));
        }
        return best;
      };
      EXPECT_LE(u.dot(s.closest_a), support(a) + 1e-12);
      EXPECT_LE(u.dot(s.closest_b), support(b) + 1e-12);
    }
  }
}

TEST(Svm, SeparatedUnitCubesGiveTheBisectorPlane) {
  const AlignedBox a(Vector3(0, 0, 0), Vector3(1, 1, 1));
  const AlignedBox b(Vector3(3, 0.5, -0.5), Vector3(4, 1.5, 0.5));
  const Separation s = svm(a, b);
  EXPECT_EQ(s.status, SeparationStatus::kSeparated);
  EXPECT_NEAR(s.margin, 2.0, 1e-15);
  EXPECT_NEAR(s.plane.normal().x(), 1.0, 1e-15);
  EXPECT_NEAR(s.plane.normal().y(), 0.0, 1e-15);
  EXPECT_NEAR(s.plane.normal().z(), 0.0, 1e-15);
  EXPECT_NEAR(s.plane.offset(), -2.0, 1e-15);
}

TEST(Svm, SwappedArgumentsGiveExactlyTheFlippedPlane) {
  SceneGenerator gen(14);
  const auto expect_flipped = [](const Points& a, const Points& b) {
    const Separation ab = svm(a, b);
    const Separation ba = svm(b, a);
    EXPECT_EQ(ab.status, ba.status);
    EXPECT_EQ(ab.plane.normal().x(), -ba.plane.normal().x());
    EXPECT_EQ(ab.plane.normal().y(), -ba.plane.normal().y());
    EXPECT_EQ(ab.plane.normal().z(), -ba.plane.normal().z());
    EXPECT_EQ(ab.plane.offset(), -ba.plane.offset());
    EXPECT_EQ(ab.plane, ba.plane.flipped());
    EXPECT_EQ(ab.margin, ba.margin);
    EXPECT_EQ(ab.closest_a, ba.closest_b);
    EXPECT_EQ(ab.closest_b, ba.closest_a);
    EXPECT_EQ(ab.iterations, ba.iterations);
  };
  for (int pair = 0; pair < 500; ++pair) {
    // Separated, nearly touching and overlapping pairs alike.
    const AlignedBox robot = gen.box(gen.uniformVector(-5.0, 5.0), 0.1, 0.5);
    const SweptBox swept =
        gen.sweptBox(robot.center() + gen.uniform(0.0, 1.0) * gen.unitVector(), 0.1, 0.5, 0.3, 1.5);
    expect_flipped(toPoints(robot), swept.polytope().vertices());
    const Points a = gen.cloud(gen.uniformVector(-1, 1), 0.5, gen.uniformInt(1, 20));
    const Points b = gen.cloud(gen.uniformVector(-1, 1), 0.5, gen.uniformInt(1, 20));
    expect_flipped(a, b);
  }
  // Exact face, edge and corner contact of grid-aligned boxes.
  const AlignedBox cell(Vector3(0, 0, 0), Vector3(1, 1, 1));
  for (const Vector3& offset : {Vector3(1, 0, 0), Vector3(1, 1, 0), Vector3(1, 1, 1),
                                Vector3(0, -1, 0), Vector3(0.5, 0.5, 0.5)}) {
    expect_flipped(toPoints(cell), toPoints(cell.translated(offset)));
  }
}

TEST(Svm, ResultDependsOnlyOnThePointSets) {
  SceneGenerator gen(15);
  for (int pair = 0; pair < 300; ++pair) {
    Points a = gen.cloud(gen.uniformVector(-1, 1), 0.5, gen.uniformInt(1, 16));
    Points b = gen.cloud(gen.uniformVector(-1, 1), 0.5, gen.uniformInt(1, 16));
    const Separation reference = svm(a, b);
    // Reorder and duplicate vertices.
    a.push_back(a[static_cast<std::size_t>(gen.uniformInt(0, static_cast<int>(a.size()) - 1))]);
    std::shuffle(a.begin(), a.end(), gen.rng());
    std::shuffle(b.begin(), b.end(), gen.rng());
    const Separation permuted = svm(a, b);
    EXPECT_EQ(reference.status, permuted.status);
    EXPECT_EQ(reference.plane, permuted.plane);
    EXPECT_EQ(reference.margin, permuted.margin);
    EXPECT_EQ(reference.closest_a, permuted.closest_a);
    EXPECT_EQ(reference.closest_b, permuted.closest_b);
  }
}

TEST(Svm, RepeatedAndConcurrentCallsAreBitIdentical) {
  SceneGenerator gen(16);
  std::vector<std::pair<Points, Points>> pairs;
  for (int k = 0; k < 200; ++k) {
    pairs.emplace_back(gen.cloud(gen.uniformVector(-1, 1), 0.5, 8),
                       gen.cloud(gen.uniformVector(-1, 1), 0.5, 16));
  }
  std::vector<Separation> first(pairs.size());
  std::vector<Separation> second(pairs.size());
  std::thread worker([&] {
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      first[k] = svm(pairs[k].first, pairs[k].second);
    }
  });
  for (std::size_t k = pairs.size(); k-- > 0;) {
    second[k] = svm(pairs[k].second, pairs[k].first);
  }
  worker.join();
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    EXPECT_EQ(first[k].plane, second[k].plane.flipped());
    EXPECT_EQ(first[k].plane, svm(pairs[k].first, pairs[k].second).plane);
  }
}

TEST(Svm, BoxAndPolytopeOverloadsAgreeBitForBit) {
  SceneGenerator gen(17);
  for (int k = 0; k < 200; ++k) {
    const AlignedBox a = gen.box(gen.uniformVector(-2, 2), 0.1, 1.0);
    const AlignedBox b = gen.box(gen.uniformVector(-2, 2), 0.1, 1.0);
    const Separation boxes = svm(a, b);
    EXPECT_EQ(boxes.plane, svm(ConvexPolytope(a), ConvexPolytope(b)).plane);
    EXPECT_EQ(boxes.plane, svm(toPoints(a), toPoints(b)).plane);
    EXPECT_EQ(boxes.plane, svm(a, ConvexPolytope(b)).plane);
    EXPECT_EQ(boxes.plane, svm(ConvexPolytope(a), b).plane);
    EXPECT_EQ(boxes.margin, svm(a, ConvexPolytope(b)).margin);
  }
}

TEST(Svm, FaceContactIsTouchingWithTheContactPlane) {
  const AlignedBox a(Vector3(0, 0, 0), Vector3(1, 1, 1));
  const AlignedBox b(Vector3(1, 0.2, 0.3), Vector3(2, 0.8, 0.5));
  const Separation s = svm(a, b);
  EXPECT_EQ(s.status, SeparationStatus::kTouching);
  EXPECT_NEAR(s.margin, 0.0, 1e-12);
  EXPECT_NEAR(s.plane.normal().x(), 1.0, 1e-12);
  EXPECT_NEAR(s.plane.offset(), -1.0, 1e-12);
  expectSeparates(s.plane, toPoints(a), toPoints(b), 1e-12);
}

TEST(Svm, EdgeAndCornerContactAreTouchingWithAWeaklySeparatingPlane) {
  const AlignedBox a(Vector3(0, 0, 0), Vector3(1, 1, 1));
  for (const Vector3& offset : {Vector3(1, 1, 0), Vector3(1, 1, 1), Vector3(-1, 0.5, -1)}) {
    const AlignedBox b = a.translated(offset);
    const Separation s = svm(a, b);
    EXPECT_EQ(s.status, SeparationStatus::kTouching) << offset.transpose();
    EXPECT_NEAR(s.margin, 0.0, 1e-12);
    expectSeparates(s.plane, toPoints(a), toPoints(b), 1e-12);
  }
}

TEST(Svm, GapBelowToleranceIsTouchingWithTheSvmPlane) {
  const AlignedBox a(Vector3(0, 0, 0), Vector3(1, 1, 1));
  const AlignedBox b(Vector3(1 + 1e-10, 0, 0), Vector3(2, 1, 1));
  const Separation s = svm(a, b);
  EXPECT_EQ(s.status, SeparationStatus::kTouching);
  EXPECT_NEAR(s.margin, 1e-10, 1e-15);
  EXPECT_NEAR(s.plane.normal().x(), 1.0, 1e-12);
  EXPECT_EQ(svm(a, b, 1e-11).status, SeparationStatus::kSeparated);
}

TEST(Svm, OverlappingBoxesReportThePenetrationDepth) {
  const AlignedBox a(Vector3(0, 0, 0), Vector3(1, 1, 1));
  const AlignedBox b(Vector3(0.9, -0.5, 0.2), Vector3(2, 0.6, 0.7));
  const Separation s = svm(a, b);
  EXPECT_EQ(s.status, SeparationStatus::kOverlapping);
  EXPECT_NEAR(s.margin, -0.1, 1e-12);
  EXPECT_NEAR(s.plane.normal().x(), 1.0, 1e-12);
  EXPECT_TRUE(s.plane.normal().allFinite());
  EXPECT_TRUE(std::isfinite(s.plane.offset()));
  // Shifting the plane by half the depth each way separates the sets.
  expectSeparates(s.plane.shifted(0.05), toPoints(a), {}, 1e-12);
  expectSeparates(s.plane.shifted(-0.05), {}, toPoints(b), 1e-12);
}

TEST(Svm, OverlappingRandomSetsHaveFinitePlanesAndNegativeMargins) {
  SceneGenerator gen(18);
  int checked = 0;
  for (int k = 0; k < 300; ++k) {
    const Vector3 c = gen.uniformVector(-1, 1);
    const Points a = gen.cloud(c, 0.5, gen.uniformInt(4, 20));
    const Points b = gen.cloud(c + 0.05 * gen.unitVector(), 0.5, gen.uniformInt(4, 20));
    const Separation s = svm(a, b);
    if (s.status == SeparationStatus::kSeparated) {
      continue;  // a thin cloud can miss the other one
    }
    EXPECT_TRUE(s.plane.normal().allFinite());
    EXPECT_TRUE(std::isfinite(s.plane.offset()));
    EXPECT_LE(s.margin, 1e-9);
    if (s.status != SeparationStatus::kOverlapping) {
      continue;
    }
    // The normal is the minimum-penetration direction: moving B along it by the depth makes the
    // hulls touch, moving it by less leaves them overlapping.
    const auto moved = [&b, &s](double fraction) {
      Points out = b;
      for (Vector3& p : out) {
        p -= fraction * s.margin * s.plane.normal();
      }
      return out;
    };
    EXPECT_EQ(svm(a, moved(1.0), 1e-9).status, SeparationStatus::kTouching);
    EXPECT_EQ(svm(a, moved(0.9), 1e-9).status, SeparationStatus::kOverlapping);
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(Svm, TranslationMovesOnlyTheOffset) {
  SceneGenerator gen(22);
  for (int k = 0; k < 200; ++k) {
    const Points a = gen.cloud(gen.uniformVector(-1, 1), 0.5, gen.uniformInt(1, 16));
    const Points b = gen.cloud(gen.uniformVector(-1, 1), 0.5, gen.uniformInt(1, 16));
    const Vector3 t = gen.uniformVector(-1000.0, 1000.0);
    Points at = a;
    Points bt = b;
    for (Vector3& p : at) {
      p += t;
    }
    for (Vector3& p : bt) {
      p += t;
    }
    const Separation s = svm(a, b);
    const Separation st = svm(at, bt);
    if (s.status != SeparationStatus::kSeparated || s.margin < 1e-3) {
      continue;
    }
    EXPECT_EQ(st.status, SeparationStatus::kSeparated);
    EXPECT_NEAR((s.plane.normal() - st.plane.normal()).norm(), 0.0, 1e-10);
    EXPECT_NEAR(st.plane.offset(), s.plane.offset() - st.plane.normal().dot(t), 1e-9);
    EXPECT_NEAR(st.margin, s.margin, 1e-11);
  }
}

TEST(Svm, IdenticalSinglePointsAreTouching) {
  const Points p{Vector3(1, 2, 3)};
  const Separation s = svm(p, p);
  EXPECT_EQ(s.status, SeparationStatus::kTouching);
  EXPECT_EQ(s.margin, 0.0);
}

TEST(Svm, InvalidInputsAreReportedNotThrown) {
  const Points good{Vector3(0, 0, 0), Vector3(1, 0, 0)};
  const Points empty;
  const Points with_nan{Vector3(0, 0, std::numeric_limits<double>::quiet_NaN())};
  const Points with_inf{Vector3(std::numeric_limits<double>::infinity(), 0, 0)};
  for (const Points* bad : {&empty, &with_nan, &with_inf}) {
    EXPECT_EQ(svm(good, *bad).status, SeparationStatus::kInvalidInput);
    EXPECT_EQ(svm(*bad, good).status, SeparationStatus::kInvalidInput);
    EXPECT_TRUE(std::isnan(svm(good, *bad).margin));
  }
  EXPECT_STREQ(toString(SeparationStatus::kInvalidInput), "invalid_input");
  EXPECT_STREQ(toString(SeparationStatus::kSeparated), "separated");
  EXPECT_STREQ(toString(SeparationStatus::kTouching), "touching");
  EXPECT_STREQ(toString(SeparationStatus::kOverlapping), "overlapping");
}

TEST(SnapToPoints, TouchesTheObstacleAndKeepsTheNormal) {
  SceneGenerator gen(19);
  for (int k = 0; k < 200; ++k) {
    const AlignedBox robot = gen.box(gen.uniformVector(-3, 3), 0.1, 0.5);
    const SweptBox swept = gen.sweptBox(robot.center(), 0.1, 0.3, 0.3, 1.0);
    const AlignedBox obstacle = gen.box(robot.center() + 2.0 * gen.unitVector(), 0.2, 1.0);
    const ConvexPolytope region = swept.polytope();
    const Separation s = svm(region, obstacle);
    if (s.status != SeparationStatus::kSeparated) {
      continue;
    }
    const Hyperplane snapped = snapToPoints(s.plane, obstacle);
    EXPECT_NEAR((snapped.normal() - s.plane.normal()).norm(), 0.0, 1e-15);
    EXPECT_NEAR(ConvexPolytope(obstacle).minAlong(snapped.normal()) + snapped.offset(), 0.0, 1e-12);
    // The robot's side only grows.
    EXPECT_LE(snapped.offset(), s.plane.offset() + 1e-15);
    EXPECT_TRUE(region.inHalfSpace(snapped, 1e-12));
    EXPECT_EQ(snapped, snapToPoints(s.plane, ConvexPolytope(obstacle)));
  }
  EXPECT_THROW(static_cast<void>(snapToPoints(Hyperplane(), Points{})), std::invalid_argument);
}

TEST(SnapToPoints, SnapThenShiftKeepsTheRobotShapeOffTheObstacle) {
  // Fig. 6.4: SVM between sweep and obstacle, snap to the obstacle, shift by the robot shape;
  // every position p allowed by the result keeps R0 + p out of the obstacle.
  SceneGenerator gen(20);
  int checked = 0;
  for (int k = 0; k < 200; ++k) {
    const SweptBox swept = gen.sweptBox(gen.uniformVector(-3, 3), 0.1, 0.4, 0.3, 1.0);
    const AlignedBox obstacle = gen.box(swept.from + 1.5 * gen.unitVector(), 0.2, 1.0);
    const Separation s = svm(swept.polytope(), obstacle);
    if (s.status != SeparationStatus::kSeparated) {
      continue;
    }
    const Hyperplane constraint = shiftByShape(snapToPoints(s.plane, obstacle), swept.shape);
    EXPECT_EQ(constraint, geometry::bufferBy(snapToPoints(s.plane, obstacle), swept.shape));
    // The discrete segment itself satisfies the constraint (Remark 2).
    EXPECT_LE(constraint.signedDistance(swept.from), 1e-12);
    EXPECT_LE(constraint.signedDistance(swept.to), 1e-12);
    for (int j = 0; j < 50; ++j) {
      Vector3 p = swept.from + gen.uniformVector(-2, 2);
      const double d = constraint.signedDistance(p);
      if (d > -1e-6) {
        p -= (d + gen.uniform(1e-6, 0.5)) * constraint.normal();
      }
      EXPECT_FALSE(intersects(swept.shape.translated(p), obstacle));
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(ShiftByShape, RlssBufferedSvmKeepsBothRobotsApart) {
  // Sec. 4.5.3.1: each robot shifts the shared SVM by its own shape; positions allowed for robot
  // i and robot j then keep their shapes on opposite sides of the SVM.
  SceneGenerator gen(21);
  for (int k = 0; k < 200; ++k) {
    const AlignedBox shape_i =
        AlignedBox::fromCenterSize(Vector3::Zero(), gen.uniformVector(0.1, 0.4));
    const AlignedBox shape_j =
        AlignedBox::fromCenterSize(Vector3::Zero(), gen.uniformVector(0.1, 0.4));
    const Vector3 pi = gen.uniformVector(-3, 3);
    const Vector3 pj = pi + gen.uniform(0.8, 2.0) * gen.unitVector();
    const Separation si = svm(shape_i.translated(pi), shape_j.translated(pj));
    const Separation sj = svm(shape_j.translated(pj), shape_i.translated(pi));
    ASSERT_EQ(si.status, SeparationStatus::kSeparated);
    EXPECT_EQ(si.plane, sj.plane.flipped());
    const Hyperplane bi = shiftByShape(si.plane, shape_i);
    const Hyperplane bj = shiftByShape(sj.plane, shape_j);
    EXPECT_LE(bi.signedDistance(pi), 1e-12);
    EXPECT_LE(bj.signedDistance(pj), 1e-12);
    for (int t = 0; t < 20; ++t) {
      Vector3 qi = pi + gen.uniformVector(-1, 1);
      Vector3 qj = pj + gen.uniformVector(-1, 1);
      qi -= std::max(0.0, bi.signedDistance(qi) + 1e-6) * bi.normal();
      qj -= std::max(0.0, bj.signedDistance(qj) + 1e-6) * bj.normal();
      EXPECT_FALSE(intersects(shape_i.translated(qi), shape_j.translated(qj)));
    }
  }
}

}  // namespace
}  // namespace mrnav::collision
