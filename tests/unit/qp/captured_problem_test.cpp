// Regression tests on QPs captured from the planners (tests/data/qp/).

#include "qp/qp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace mrnav::qp {
namespace {

/// Reads the text format of tests/data/qp/*.txt (described in each file's header); std::stod
/// reads the "inf" and "-inf" an ostream writes.
Problem loadProblem(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error("cannot open " + path);
  }
  std::string line;
  int n = -1;
  int m = -1;
  std::vector<Triplet> hessian;
  std::vector<Triplet> rows;
  Problem p;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') {
      continue;
    }
    std::istringstream fields(line);
    if (n < 0) {
      fields >> n >> m;
      p.linear = VectorX::Zero(n);
      p.var_lower = VectorX::Zero(n);
      p.var_upper = VectorX::Zero(n);
      p.lower = VectorX::Zero(m);
      p.upper = VectorX::Zero(m);
      continue;
    }
    std::string tag;
    std::string a;
    std::string b;
    std::string c;
    std::string d;
    fields >> tag >> a >> b >> c;
    if (tag == "H" || tag == "A") {
      (tag == "H" ? hessian : rows).emplace_back(std::stoi(a), std::stoi(b), std::stod(c));
    } else if (tag == "c") {
      fields >> d;
      const int j = std::stoi(a);
      p.linear[j] = std::stod(b);
      p.var_lower[j] = std::stod(c);
      p.var_upper[j] = std::stod(d);
    } else if (tag == "r") {
      const int r = std::stoi(a);
      p.lower[r] = std::stod(b);
      p.upper[r] = std::stod(c);
    } else {
      throw std::runtime_error("unknown line in " + path + ": " + line);
    }
  }
  p.hessian.resize(n, n);
  p.hessian.setFromTriplets(hessian.begin(), hessian.end());
  p.constraints.resize(m, n);
  p.constraints.setFromTriplets(rows.begin(), rows.end());
  return p;
}

Result solveWith(const Problem& p, Backend backend) {
  SolverSettings s;
  s.backend = backend;
  return makeSolver(s)->solve(p);
}

// A feasible DREAM QP whose bounds are large (scaled support ~1e5) while the starting
// multipliers are far from stationary (~5e-2): the Farkas test must not call it infeasible.
TEST(MrnavIpmCaptured, FeasibleDreamQpIsNotDeclaredInfeasible) {
  const Problem p = loadProblem(std::string(MRNAV_TEST_DATA_DIR) + "/qp/dream_farkas_false_positive.txt");
  ASSERT_EQ(p.numVariables(), 84);
  ASSERT_EQ(p.numConstraints(), 187);
  const Result reference = solveWith(p, Backend::kAlglibDenseIpm);
  ASSERT_EQ(reference.status, Status::kOptimal) << reference.message;

  const Result r = solveWith(p, Backend::kMrnavIpm);
  ASSERT_EQ(r.status, Status::kOptimal) << r.message;
  EXPECT_LE(r.max_violation, 1e-6);
  EXPECT_NEAR(r.objective, reference.objective, 1e-6 * std::abs(reference.objective));
  EXPECT_LE(r.iterations, 30);
}

// DREAM QPs in workspace coordinates whose last piece is short (0.039 s and 0.140 s): Hessian
// entries up to ~1e18 cancel in Hx, so the dual residual cannot fall below ~1e-16 |H||x|; measured
// against |Hx| the solve stalled at the iteration cap (docs/qp.md "Ill-conditioning").
TEST(MrnavIpmCaptured, DreamQpWithAShortPieceConverges) {
  for (const char* name : {"dream_short_piece_0039.txt", "dream_short_piece_0140.txt"}) {
    SCOPED_TRACE(name);
    const Problem p = loadProblem(std::string(MRNAV_TEST_DATA_DIR) + "/qp/" + name);
    ASSERT_EQ(p.numVariables(), 210);
    const Result r = solveWith(p, Backend::kMrnavIpm);
    ASSERT_EQ(r.status, Status::kOptimal) << r.message;
    EXPECT_LE(r.max_violation, 1e-6);
    EXPECT_LE(r.iterations, 50);
  }
}

// On the 0.140 s problem the objective's own rounding error (~1e-16 x'|H|x) is ~10, so the
// dense IPM's optimum is a fair reference to 1e-3 relative.
TEST(MrnavIpmCaptured, DreamQpWithAShortPieceMatchesTheDenseIpm) {
  const Problem p = loadProblem(std::string(MRNAV_TEST_DATA_DIR) + "/qp/dream_short_piece_0140.txt");
  const Result reference = solveWith(p, Backend::kAlglibDenseIpm);
  ASSERT_EQ(reference.status, Status::kOptimal) << reference.message;
  const Result r = solveWith(p, Backend::kMrnavIpm);
  ASSERT_EQ(r.status, Status::kOptimal) << r.message;
  EXPECT_NEAR(r.objective, reference.objective, 1e-3 * std::abs(reference.objective));
}

}  // namespace
}  // namespace mrnav::qp
