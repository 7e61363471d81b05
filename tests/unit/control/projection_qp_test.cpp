#include "control/projection_qp.hpp"

#include "qp/qp.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace mrnav::control {
namespace {

qp::Result packaged(const Vector3& target, const std::vector<HalfSpace>& rows) {
  qp::ProblemBuilder b(3);
  for (int i = 0; i < 3; ++i) {
    b.addHessian(i, i, 1.0);
    b.addLinear(i, -target[i]);
  }
  for (const HalfSpace& h : rows) {
    b.addRow({0, 1, 2}, {h.normal.x(), h.normal.y(), h.normal.z()}, -std::numeric_limits<double>::infinity(),
             h.bound);
  }
  qp::SolverSettings s;
  s.tolerance = 1e-10;
  return qp::makeSolver(s)->solve(b.build());
}

TEST(ProjectionQp, UnconstrainedTargetIsItsOwnProjection) {
  const ProjectionResult r = projectOntoPolyhedron(Vector3(1, 2, 3), {{Vector3(1, 0, 0), 5.0}});
  EXPECT_EQ(r.status, ProjectionStatus::kOptimal);
  EXPECT_EQ(r.num_active, 0);
  EXPECT_EQ(r.x, Vector3(1, 2, 3));
}

TEST(ProjectionQp, ProjectsOntoAFaceAnEdgeAndAVertexOfTheBox) {
  std::vector<HalfSpace> box;
  for (int i = 0; i < 3; ++i) {
    box.push_back({Vector3::Unit(i), 1.0});
    box.push_back({-Vector3::Unit(i), 1.0});
  }
  EXPECT_TRUE(projectOntoPolyhedron(Vector3(3, 0, 0), box).x.isApprox(Vector3(1, 0, 0)));
  EXPECT_TRUE(projectOntoPolyhedron(Vector3(3, -3, 0.5), box).x.isApprox(Vector3(1, -1, 0.5)));
  const ProjectionResult vertex = projectOntoPolyhedron(Vector3(3, -3, 4), box);
  EXPECT_TRUE(vertex.x.isApprox(Vector3(1, -1, 1)));
  EXPECT_EQ(vertex.num_active, 3);
}

TEST(ProjectionQp, DetectsInfeasibleHalfSpaces) {
  const ProjectionResult r = projectOntoPolyhedron(Vector3::Zero(), {{Vector3(1, 0, 0), -1.0}, {Vector3(-1, 0, 0), -1.0}});
  EXPECT_EQ(r.status, ProjectionStatus::kInfeasible);
  std::vector<HalfSpace> tetra{{Vector3(1, 1, 1), -1.0}, {Vector3(-1, 0, 0), 0.0}, {Vector3(0, -1, 0), 0.0},
                               {Vector3(0, 0, -1), 0.0}};
  EXPECT_EQ(projectOntoPolyhedron(Vector3(2, 2, 2), tetra).status, ProjectionStatus::kInfeasible);
}

TEST(ProjectionQp, HandlesDuplicateAndDependentRows) {
  const std::vector<HalfSpace> rows{{Vector3(1, 0, 0), 1.0}, {Vector3(2, 0, 0), 2.0}, {Vector3(1, 0, 0), 1.0},
                                    {Vector3(1, 1, 0), 1.0}, {Vector3(0, 1, 0), 0.0}};
  const ProjectionResult r = projectOntoPolyhedron(Vector3(5, 5, 5), rows);
  ASSERT_EQ(r.status, ProjectionStatus::kOptimal);
  EXPECT_TRUE(r.x.isApprox(Vector3(1, 0, 5)));
}

TEST(ProjectionQp, NearlyOpposedRowsWithABoxAreInfeasibleNotFarAway) {
  // Two teammates straight left and right of a robot in a symmetric swap: the rows only meet at
  // x ~ 900, outside the box |x|_inf <= 2.
  std::vector<HalfSpace> rows{{Vector3(-0.00010146692328814743, 0.99999999485223179, 0), -0.093322773026906461},
                              {Vector3(-0.00010146692333087275, -0.99999999485223157, 0), -0.093322773026866326}};
  for (int i = 0; i < 3; ++i) {
    rows.push_back({Vector3::Unit(i), 2.0});
    rows.push_back({-Vector3::Unit(i), 2.0});
  }
  const ProjectionResult r = projectOntoPolyhedron(Vector3(-3, 0, 0), rows);
  EXPECT_EQ(r.status, ProjectionStatus::kInfeasible);
  EXPECT_LT(r.x.norm(), 1e3);
}

TEST(ProjectionQp, AgreesWithThePackagedIpmOnRandomPolyhedra) {
  std::mt19937 rng(42);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_int_distribution<int> count(1, 40);
  int feasible = 0;
  int infeasible = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<HalfSpace> rows;
    const int m = count(rng);
    for (int k = 0; k < m; ++k) {
      const Vector3 a(normal(rng), normal(rng), normal(rng));
      rows.push_back({a, normal(rng) + 0.5});
    }
    const Vector3 target(3 * normal(rng), 3 * normal(rng), 3 * normal(rng));
    const ProjectionResult mine = projectOntoPolyhedron(target, rows);
    const qp::Result ref = packaged(target, rows);
    ASSERT_TRUE(mine.status == ProjectionStatus::kOptimal || mine.status == ProjectionStatus::kInfeasible) << "trial " << trial;
    if (ref.status == qp::Status::kOptimal) {
      ASSERT_EQ(mine.status, ProjectionStatus::kOptimal) << "trial " << trial;
      EXPECT_LT((mine.x - ref.solution.head<3>()).norm(), 1e-5) << "trial " << trial;
      for (const HalfSpace& h : rows) {
        EXPECT_LE(h.normal.dot(mine.x) - h.bound, 1e-9 * h.normal.norm());
      }
      ++feasible;
    } else {
      ASSERT_EQ(ref.status, qp::Status::kInfeasible) << "trial " << trial;
      EXPECT_EQ(mine.status, ProjectionStatus::kInfeasible) << "trial " << trial;
      ++infeasible;
    }
  }
  EXPECT_GT(feasible, 50);
  EXPECT_GT(infeasible, 50);
}

}  // namespace
}  // namespace mrnav::control
