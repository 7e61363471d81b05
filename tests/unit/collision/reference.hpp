#pragma once
// Independent reference implementations for the collision tests: the hard-margin SVM as the
// (d+1)-variable QP of Sec. 3.1.1, brute-force hull distances over feature pairs, analytic
// distances of swept boxes, and seeded generators of test scenes.

#include "core/types.hpp"
#include "geometry/aligned_box.hpp"
#include "geometry/convex_polytope.hpp"
#include "qp/qp.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

namespace mrnav::collision::test {

using geometry::AlignedBox;
using geometry::ConvexPolytope;

// Unit normal and offset of the reference SVM: A in n.x + a <= -1, B in n.x + a >= 1.
struct ReferencePlane {
  Vector3 normal;
  double offset;
};

// The (d+1)-variable QP of Sec. 3.1.1, min |n|^2 s.t. n.x + a <= -1 (A), n.x + a >= 1 (B), in
// coordinates centred on the points' mean `center` (translation only changes a; centring keeps
// the QP well scaled for points far from the origin).
inline qp::Problem svmQp(const Points& a, const Points& b, const Vector3& center) {
  qp::ProblemBuilder builder(4);
  for (int k = 0; k < 3; ++k) {
    builder.addHessian(k, k, 2.0);
  }
  const double inf = std::numeric_limits<double>::infinity();
  for (const Vector3& p : a) {
    const Vector3 x = p - center;
    builder.addRow({0, 1, 2, 3}, {x.x(), x.y(), x.z(), 1.0}, -inf, -1.0);
  }
  for (const Vector3& p : b) {
    const Vector3 x = p - center;
    builder.addRow({0, 1, 2, 3}, {x.x(), x.y(), x.z(), 1.0}, 1.0, inf);
  }
  return builder.build();
}

inline Vector3 meanPoint(const Points& a, const Points& b) {
  Vector3 sum = Vector3::Zero();
  for (const Vector3& p : a) {
    sum += p;
  }
  for (const Vector3& p : b) {
    sum += p;
  }
  return sum / static_cast<double>(a.size() + b.size());
}

// Solves the SVM QP with the first of `solvers` that reports optimal and returns the plane
// normalised to a unit normal in world coordinates; nullopt when none does.
inline std::optional<ReferencePlane> solveSvmQp(const Points& a, const Points& b,
                                                const std::vector<const qp::Solver*>& solvers,
                                                std::size_t* used = nullptr) {
  const Vector3 center = meanPoint(a, b);
  const qp::Problem problem = svmQp(a, b, center);
  for (std::size_t k = 0; k < solvers.size(); ++k) {
    const qp::Result result = solvers[k]->solve(problem);
    if (result.status != qp::Status::kOptimal) {
      continue;
    }
    if (used != nullptr) {
      *used = k;
    }
    const Vector3 n = result.solution.head<3>();
    const double norm = n.norm();
    return ReferencePlane{n / norm, (result.solution[3] - n.dot(center)) / norm};
  }
  return std::nullopt;
}

inline double pointSegmentDistance(const Vector3& p, const Vector3& a, const Vector3& b) {
  const Vector3 d = b - a;
  const double dd = d.squaredNorm();
  const double t = dd > 0.0 ? std::clamp((p - a).dot(d) / dd, 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

inline double pointTriangleDistance(const Vector3& p, const Vector3& a, const Vector3& b,
                                    const Vector3& c) {
  const Vector3 n = (b - a).cross(c - a);
  const double nn = n.squaredNorm();
  double best = std::min({pointSegmentDistance(p, a, b), pointSegmentDistance(p, b, c),
                          pointSegmentDistance(p, c, a)});
  if (nn > 1e-24 * (b - a).squaredNorm() * (c - a).squaredNorm()) {
    const Vector3 q = p - n * (n.dot(p - a) / nn);
    const double u = n.dot((b - q).cross(c - q)) / nn;
    const double v = n.dot((c - q).cross(a - q)) / nn;
    const double w = 1.0 - u - v;
    if (u >= 0.0 && v >= 0.0 && w >= 0.0) {
      best = std::min(best, (p - q).norm());
    }
  }
  return best;
}

inline double segmentSegmentDistance(const Vector3& p1, const Vector3& q1, const Vector3& p2,
                                     const Vector3& q2) {
  double best = std::min({pointSegmentDistance(p1, p2, q2), pointSegmentDistance(q1, p2, q2),
                          pointSegmentDistance(p2, p1, q1), pointSegmentDistance(q2, p1, q1)});
  const Vector3 d1 = q1 - p1;
  const Vector3 d2 = q2 - p2;
  const Vector3 r = p1 - p2;
  const double a = d1.dot(d1);
  const double e = d2.dot(d2);
  const double b = d1.dot(d2);
  const double c = d1.dot(r);
  const double f = d2.dot(r);
  const double det = a * e - b * b;
  if (det > 1e-14 * a * e) {
    const double s = (b * f - c * e) / det;
    const double t = (a * f - b * c) / det;
    if (s >= 0.0 && s <= 1.0 && t >= 0.0 && t <= 1.0) {
      best = std::min(best, (p1 + s * d1 - p2 - t * d2).norm());
    }
  }
  return best;
}

// Distance between hull(A) and hull(B) by enumeration of vertex-triangle and edge-edge pairs
// (exact for separated hulls: the nearest features of two polytopes are such a pair).
inline double bruteForceDistance(const Points& a, const Points& b) {
  double best = std::numeric_limits<double>::infinity();
  const auto vertex_triangle = [&best](const Points& vs, const Points& ts) {
    for (const Vector3& p : vs) {
      if (ts.size() < 3) {
        for (std::size_t i = 0; i < ts.size(); ++i) {
          for (std::size_t j = i; j < ts.size(); ++j) {
            best = std::min(best, pointSegmentDistance(p, ts[i], ts[j]));
          }
        }
      }
      for (std::size_t i = 0; i < ts.size(); ++i) {
        for (std::size_t j = i + 1; j < ts.size(); ++j) {
          for (std::size_t k = j + 1; k < ts.size(); ++k) {
            best = std::min(best, pointTriangleDistance(p, ts[i], ts[j], ts[k]));
          }
        }
      }
    }
  };
  vertex_triangle(a, b);
  vertex_triangle(b, a);
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = i; j < a.size(); ++j) {
      for (std::size_t k = 0; k < b.size(); ++k) {
        for (std::size_t l = k; l < b.size(); ++l) {
          best = std::min(best, segmentSegmentDistance(a[i], a[j], b[k], b[l]));
        }
      }
    }
  }
  return best;
}

// Golden-section minimum of a convex function on [lo, hi].
template <typename F>
double minimiseConvex(const F& f, double lo, double hi, int iterations = 200) {
  const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - ratio * (hi - lo);
  double x2 = lo + ratio * (hi - lo);
  double f1 = f(x1);
  double f2 = f(x2);
  for (int k = 0; k < iterations; ++k) {
    if (f1 < f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - ratio * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + ratio * (hi - lo);
      f2 = f(x2);
    }
  }
  return std::min({f1, f2, f(lo), f(hi)});
}

// Analytic distance of two boxes: the norm of the per-axis gaps.
inline double boxBoxDistance(const AlignedBox& a, const AlignedBox& b) {
  const Vector3 gap = (a.min() - b.max()).cwiseMax(b.min() - a.max()).cwiseMax(0.0);
  return gap.norm();
}

// A box shape at the origin swept from `from` to `to` (App. A, Lemma 5), kept analytically.
struct SweptBox {
  AlignedBox shape;
  Vector3 from;
  Vector3 to;

  [[nodiscard]] AlignedBox at(double t) const { return shape.translated(from + t * (to - from)); }
  [[nodiscard]] ConvexPolytope polytope() const { return geometry::sweep(shape, from, to); }
};

// Distance of a swept box and a box: min over t of the box distance (convex in t).
inline double sweptBoxDistance(const SweptBox& s, const AlignedBox& box) {
  return minimiseConvex([&](double t) { return boxBoxDistance(s.at(t), box); }, 0.0, 1.0);
}

// Distance of two swept boxes: min over (s, t) of the box distance (jointly convex).
inline double sweptSweptDistance(const SweptBox& p, const SweptBox& q) {
  return minimiseConvex(
      [&](double s) {
        return minimiseConvex([&](double t) { return boxBoxDistance(p.at(s), q.at(t)); }, 0.0, 1.0,
                              120);
      },
      0.0, 1.0, 120);
}

// Seeded scene generator.
class SceneGenerator {
 public:
  explicit SceneGenerator(std::uint64_t seed) : rng_(seed) {}

  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  int uniformInt(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  Vector3 uniformVector(double lo, double hi) {
    return Vector3(uniform(lo, hi), uniform(lo, hi), uniform(lo, hi));
  }
  Vector3 unitVector() {
    std::normal_distribution<double> normal(0.0, 1.0);
    Vector3 v(normal(rng_), normal(rng_), normal(rng_));
    while (v.norm() < 1e-6) {
      v = Vector3(normal(rng_), normal(rng_), normal(rng_));
    }
    return v.normalized();
  }
  // Box with edges in [lo, hi] centred at `center`.
  AlignedBox box(const Vector3& center, double lo, double hi) {
    return AlignedBox::fromCenterSize(center, uniformVector(lo, hi));
  }
  // Robot-like sweep: a box shape of edges [lo, hi] moved by [min_len, max_len] from `start`.
  SweptBox sweptBox(const Vector3& start, double lo, double hi, double min_len, double max_len) {
    const AlignedBox shape = AlignedBox::fromCenterSize(Vector3::Zero(), uniformVector(lo, hi));
    return SweptBox{shape, start, start + uniform(min_len, max_len) * unitVector()};
  }
  // n points in a ball of `radius` around `center`; flat clouds now and then.
  Points cloud(const Vector3& center, double radius, int n) {
    Points out;
    const bool flat = uniformInt(0, 9) == 0;
    const Vector3 flat_normal = unitVector();
    for (int k = 0; k < n; ++k) {
      Vector3 d = unitVector() * radius * std::cbrt(uniform(0.0, 1.0));
      if (flat) {
        d -= d.dot(flat_normal) * flat_normal;
      }
      out.push_back(center + d);
    }
    return out;
  }
  std::mt19937_64& rng() { return rng_; }

 private:
  std::mt19937_64 rng_;
};

}  // namespace mrnav::collision::test
