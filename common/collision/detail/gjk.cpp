#include "collision/detail/gjk.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mrnav::collision::detail {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
// Relative duality-gap tolerance of the termination (KKT) test on |v|^2.
constexpr double kGapRelTol = 1e-12;
// Rounding allowance of the gap test, times max|w| max(max|w|, data scale): an iterate off by
// eps times the data scale (rounding of a - b and of the sub-distance) changes the gap by about
// that times max|w|.
constexpr double kGapRounding = 64.0 * kEps;
// |v| below this fraction of the data scale (max|w|, extents, coordinates) is rounding noise:
// the hulls touch or intersect.
constexpr double kZeroRel = 1e-13;
// Relative tolerance of the convex hull (fraction of the point set's extent).
constexpr double kHullRelTol = 1e-12;
// Hard cap on GJK iterations; convergence normally takes fewer than 10.
constexpr int kMaxIterations = 128;

bool lexLess(const Vector3& p, const Vector3& q) { return lexCompare(p, q) < 0; }

// The point minimising d.p; ties go to the lexicographically smallest point.
const Vector3& minAlong(PointSpan s, const Vector3& d) {
  const Vector3* best = s.data;
  double best_value = d.dot(*best);
  for (const Vector3* p = s.data + 1; p != s.end(); ++p) {
    const double value = d.dot(*p);
    if (value < best_value || (value == best_value && lexLess(*p, *best))) {
      best = p;
      best_value = value;
    }
  }
  return *best;
}

// The point maximising d.p; ties go to the lexicographically smallest point.
const Vector3& maxAlong(PointSpan s, const Vector3& d) {
  const Vector3* best = s.data;
  double best_value = d.dot(*best);
  for (const Vector3* p = s.data + 1; p != s.end(); ++p) {
    const double value = d.dot(*p);
    if (value > best_value || (value == best_value && lexLess(*p, *best))) {
      best = p;
      best_value = value;
    }
  }
  return *best;
}

struct Bounds {
  Vector3 lo;
  Vector3 hi;
};

Bounds bounds(PointSpan s) {
  // Accumulated in locals: through the returned struct, which the compiler must assume may alias
  // the points, every step waited on a store-to-load round trip.
  Vector3 lo = *s.data;
  Vector3 hi = *s.data;
  for (const Vector3& p : s) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {lo, hi};
}

// Size of the data that sets the rounding level: the larger of the two extents and of the
// coordinate magnitudes (the rounding of a - b grows with |a|, |b|).
double dataScale(const Bounds& a, const Bounds& b) {
  const double extent = std::max((a.hi - a.lo).maxCoeff(), (b.hi - b.lo).maxCoeff());
  const double coordinates = std::max({a.lo.cwiseAbs().maxCoeff(), a.hi.cwiseAbs().maxCoeff(),
                                       b.lo.cwiseAbs().maxCoeff(), b.hi.cwiseAbs().maxCoeff()});
  return std::max(extent, coordinates);
}

// A vertex of the Minkowski difference with the two points it comes from.
struct Vertex {
  Vector3 a{Vector3::Zero()};
  Vector3 b{Vector3::Zero()};
  Vector3 w{Vector3::Zero()};  // a - b
};

// Vertex of hull(A) - hull(B) minimising v.w.
Vertex support(PointSpan a, PointSpan b, const Vector3& v) {
  Vertex out;
  out.a = minAlong(a, v);
  out.b = maxAlong(b, v);
  out.w = out.a - out.b;
  return out;
}

// Minimal support subset of a simplex with barycentric weights (all > 0, summing to 1).
struct SubSimplex {
  std::array<int, 4> index{};
  std::array<double, 4> lambda{};
  int size{0};
  Vector3 point{Vector3::Zero()};  // sum lambda_i w_i
  bool contains_origin{false};
};

// The sub-distance below is the signed-volume scheme: barycentric coordinates of the origin's
// projection are ratios of signed volumes computed relative to the first vertex, and when the
// projection leaves the simplex every facet on the far side is searched and the nearest wins.
// The sign tests misclassify only within the rounding level of the coordinates, so no
// thresholds are needed apart from exactly degenerate simplices.

SubSimplex single(const Vertex* s, int i0) {
  SubSimplex r;
  r.index[0] = i0;
  r.lambda[0] = 1.0;
  r.size = 1;
  r.point = s[i0].w;
  return r;
}

SubSimplex segment(const Vertex* s, int i0, int i1) {
  const Vector3& w0 = s[i0].w;
  const Vector3 e = s[i1].w - w0;
  const double ee = e.dot(e);
  if (!(ee > 0.0)) {
    return single(s, i0);
  }
  const double t = -w0.dot(e) / ee;
  if (t <= 0.0) {
    return single(s, i0);
  }
  if (t >= 1.0) {
    return single(s, i1);
  }
  SubSimplex r;
  r.index[0] = i0;
  r.index[1] = i1;
  r.lambda[0] = 1.0 - t;
  r.lambda[1] = t;
  r.size = 2;
  r.point = w0 + t * e;
  return r;
}

// Keeps the candidate of smaller norm; the first one on ties.
void keepNearest(SubSimplex& best, bool& have, const SubSimplex& candidate) {
  if (!have || candidate.point.squaredNorm() < best.point.squaredNorm()) {
    best = candidate;
    have = true;
  }
}

SubSimplex triangle(const Vertex* s, int i0, int i1, int i2) {
  const Vector3& w0 = s[i0].w;
  const Vector3 e1 = s[i1].w - w0;
  const Vector3 e2 = s[i2].w - w0;
  const Vector3 n = e1.cross(e2);
  const double nn = n.dot(n);
  SubSimplex best;
  bool have = false;
  if (!(nn > 1e-30 * e1.squaredNorm() * e2.squaredNorm())) {
    keepNearest(best, have, segment(s, i0, i1));
    keepNearest(best, have, segment(s, i0, i2));
    keepNearest(best, have, segment(s, i1, i2));
    return best;
  }
  const Vector3 q = -w0;
  const double l1 = n.dot(q.cross(e2)) / nn;
  const double l2 = n.dot(e1.cross(q)) / nn;
  const double l0 = 1.0 - l1 - l2;
  if (l0 > 0.0 && l1 > 0.0 && l2 > 0.0) {
    SubSimplex r;
    r.index = {i0, i1, i2, 0};
    r.lambda = {l0, l1, l2, 0.0};
    r.size = 3;
    r.point = w0 + l1 * e1 + l2 * e2;
    return r;
  }
  if (l2 <= 0.0) {
    keepNearest(best, have, segment(s, i0, i1));
  }
  if (l1 <= 0.0) {
    keepNearest(best, have, segment(s, i0, i2));
  }
  if (l0 <= 0.0) {
    keepNearest(best, have, segment(s, i1, i2));
  }
  return best;
}

SubSimplex tetrahedron(const Vertex* s) {
  const Vector3& w0 = s[0].w;
  const Vector3 e1 = s[1].w - w0;
  const Vector3 e2 = s[2].w - w0;
  const Vector3 e3 = s[3].w - w0;
  const double det = e1.dot(e2.cross(e3));
  SubSimplex best;
  bool have = false;
  const double scale = e1.norm() * e2.norm() * e3.norm();
  if (!(std::abs(det) > 1e-15 * scale)) {
    keepNearest(best, have, triangle(s, 1, 2, 3));
    keepNearest(best, have, triangle(s, 0, 2, 3));
    keepNearest(best, have, triangle(s, 0, 1, 3));
    keepNearest(best, have, triangle(s, 0, 1, 2));
    return best;
  }
  const Vector3 q = -w0;
  const double l1 = q.dot(e2.cross(e3)) / det;
  const double l2 = e1.dot(q.cross(e3)) / det;
  const double l3 = e1.dot(e2.cross(q)) / det;
  const double l0 = 1.0 - l1 - l2 - l3;
  if (l0 >= 0.0 && l1 >= 0.0 && l2 >= 0.0 && l3 >= 0.0) {
    SubSimplex r;
    r.index = {0, 1, 2, 3};
    r.lambda = {l0, l1, l2, l3};
    r.size = 4;
    r.point = Vector3::Zero();
    r.contains_origin = true;
    return r;
  }
  if (l0 < 0.0) {
    keepNearest(best, have, triangle(s, 1, 2, 3));
  }
  if (l1 < 0.0) {
    keepNearest(best, have, triangle(s, 0, 2, 3));
  }
  if (l2 < 0.0) {
    keepNearest(best, have, triangle(s, 0, 1, 3));
  }
  if (l3 < 0.0) {
    keepNearest(best, have, triangle(s, 0, 1, 2));
  }
  return best;
}

struct Simplex {
  std::array<Vertex, 4> v;
  std::array<double, 4> lambda{};
  int size{0};
};

// Replaces the simplex by its minimal support subset; returns the nearest point to the origin.
SubSimplex reduce(Simplex& s) {
  SubSimplex r;
  switch (s.size) {
    case 1:
      r = single(s.v.data(), 0);
      break;
    case 2:
      r = segment(s.v.data(), 0, 1);
      break;
    case 3:
      r = triangle(s.v.data(), 0, 1, 2);
      break;
    default:
      r = tetrahedron(s.v.data());
      break;
  }
  Simplex out;
  out.size = r.size;
  for (int k = 0; k < r.size; ++k) {
    out.v[static_cast<std::size_t>(k)] =
        s.v[static_cast<std::size_t>(r.index[static_cast<std::size_t>(k)])];
    out.lambda[static_cast<std::size_t>(k)] = r.lambda[static_cast<std::size_t>(k)];
  }
  s = out;
  return r;
}

bool containsW(const Simplex& s, const Vector3& w) {
  for (int k = 0; k < s.size; ++k) {
    if (s.v[static_cast<std::size_t>(k)].w == w) {
      return true;
    }
  }
  return false;
}

// Closest points a0 + sum_k lambda_k (a_k - a0), b likewise.
void closestPoints(const Simplex& s, Vector3& ca, Vector3& cb) {
  ca = s.v[0].a;
  cb = s.v[0].b;
  for (std::size_t k = 1; k < static_cast<std::size_t>(s.size); ++k) {
    ca += s.lambda[k] * (s.v[k].a - s.v[0].a);
    cb += s.lambda[k] * (s.v[k].b - s.v[0].b);
  }
}

double gapTolerance(double vv, double wmax2, double scale) {
  return kGapRelTol * vv + kGapRounding * std::sqrt(wmax2) * std::max(std::sqrt(wmax2), scale);
}

// Shared GJK iteration. With `exit_tolerance` >= 0 it stops as soon as the distance is
// certified to be above or below that value (boolean query) and reports the decision in
// `*within`.
NearestPoints runGjk(PointSpan a, PointSpan b, double exit_tolerance, bool* within) {
  NearestPoints out;
  const Bounds bounds_a = bounds(a);
  const Bounds bounds_b = bounds(b);
  const double scale = dataScale(bounds_a, bounds_b);
  Vector3 d = 0.5 * (bounds_a.lo + bounds_a.hi) - 0.5 * (bounds_b.lo + bounds_b.hi);
  if (d.isZero(0.0)) {
    d = Vector3::UnitX();
  }
  Simplex s;
  s.v[0] = support(a, b, d);
  s.lambda[0] = 1.0;
  s.size = 1;
  Vector3 v = s.v[0].w;
  double wmax2 = v.squaredNorm();
  const bool boolean_query = exit_tolerance >= 0.0;
  bool decided = false;  // boolean query answered inside the loop

  for (int iteration = 1; iteration <= kMaxIterations; ++iteration) {
    out.iterations = iteration;
    const double vv = v.squaredNorm();
    const double zero = kZeroRel * std::max(std::sqrt(wmax2), scale);
    if (vv <= zero * zero) {
      out.intersecting = true;
      out.converged = true;
      break;
    }
    if (boolean_query && std::sqrt(vv) <= exit_tolerance + zero) {
      *within = true;
      decided = true;
      out.converged = true;
      break;
    }
    const Vertex next = support(a, b, v);
    wmax2 = std::max(wmax2, next.w.squaredNorm());
    const double vw = v.dot(next.w);
    if (boolean_query && vw > (exit_tolerance + zero) * std::sqrt(vv)) {
      // v.w / |v| is a lower bound on the distance.
      *within = false;
      decided = true;
      out.converged = true;
      break;
    }
    const double gap = vv - vw;
    if (gap <= gapTolerance(vv, wmax2, scale)) {
      out.converged = true;
      break;
    }
    if (containsW(s, next.w)) {
      break;
    }
    const Simplex previous = s;
    s.v[static_cast<std::size_t>(s.size)] = next;
    ++s.size;
    const SubSimplex r = reduce(s);
    if (r.contains_origin) {
      out.intersecting = true;
      out.converged = true;
      break;
    }
    if (!(r.point.squaredNorm() < vv)) {
      // No progress at the rounding level: keep the better simplex.
      s = previous;
      break;
    }
    v = r.point;
  }

  closestPoints(s, out.closest_a, out.closest_b);
  out.distance = (out.closest_a - out.closest_b).norm();
  const double zero = kZeroRel * std::max(std::sqrt(wmax2), scale);
  if (out.distance <= zero) {
    out.intersecting = true;
  }
  if (out.intersecting) {
    out.distance = 0.0;
    out.closest_b = out.closest_a;
    out.converged = true;
  }
  if (boolean_query && !decided) {
    *within = out.intersecting || out.distance <= exit_tolerance + zero;
  }
  if (!out.converged) {
    // Stalled: report whether the final iterate satisfies the KKT test.
    const Vector3 final_v = out.closest_a - out.closest_b;
    const double vv = final_v.squaredNorm();
    const Vertex next = support(a, b, final_v);
    out.converged =
        vv - final_v.dot(next.w) <= gapTolerance(vv, std::max(wmax2, next.w.squaredNorm()), scale);
  }
  return out;
}

// h(n) = max_A n.a - min_B n.b, the support function of hull(A) - hull(B).
double differenceSupport(PointSpan a, PointSpan b, const Vector3& n) {
  return n.dot(maxAlong(a, n)) - n.dot(minAlong(b, n));
}

// A unit vector perpendicular to the unit vector `u`, chosen deterministically.
Vector3 perpendicular(const Vector3& u) {
  Eigen::Index axis = 0;
  u.cwiseAbs().minCoeff(&axis);
  return u.cross(Vector3::Unit(axis)).normalized();
}

}  // namespace

bool isValid(PointSpan points) {
  if (points.empty() || points.data == nullptr) {
    return false;
  }
  for (const Vector3& p : points) {
    if (!p.allFinite()) {
      return false;
    }
  }
  return true;
}

int lexCompare(const Vector3& p, const Vector3& q) {
  for (Eigen::Index k = 0; k < 3; ++k) {
    if (p[k] < q[k]) {
      return -1;
    }
    if (p[k] > q[k]) {
      return 1;
    }
  }
  return 0;
}

int compareSets(PointSpan a, PointSpan b) {
  const auto lex_min = [](PointSpan s) { return *std::min_element(s.begin(), s.end(), lexLess); };
  const auto lex_max = [](PointSpan s) { return *std::max_element(s.begin(), s.end(), lexLess); };
  if (const int c = lexCompare(lex_min(a), lex_min(b)); c != 0) {
    return c;
  }
  if (const int c = lexCompare(lex_max(a), lex_max(b)); c != 0) {
    return c;
  }
  // Rare: fall back to the sorted distinct points.
  const auto sorted = [](PointSpan s) {
    Points p(s.begin(), s.end());
    std::sort(p.begin(), p.end(), lexLess);
    p.erase(std::unique(p.begin(), p.end()), p.end());
    return p;
  };
  const Points sa = sorted(a);
  const Points sb = sorted(b);
  const std::size_t n = std::min(sa.size(), sb.size());
  for (std::size_t k = 0; k < n; ++k) {
    if (const int c = lexCompare(sa[k], sb[k]); c != 0) {
      return c;
    }
  }
  if (sa.size() == sb.size()) {
    return 0;
  }
  return sa.size() < sb.size() ? -1 : 1;
}

NearestPoints nearestPoints(PointSpan a, PointSpan b) {
  const NearestPoints gjk = runGjk(a, b, -1.0, nullptr);
  if (gjk.converged || gjk.intersecting) {
    return gjk;
  }
  // The KKT test failed (not observed in testing): fall back to the explicit hull.
  NearestPoints exact = nearestPointsByHull(a, b);
  exact.iterations = gjk.iterations;
  return exact;
}

bool intersects(PointSpan a, PointSpan b, double tolerance) {
  bool within = false;
  static_cast<void>(runGjk(a, b, std::max(tolerance, 0.0), &within));
  return within;
}

Penetration penetration(PointSpan a, PointSpan b) {
  Points difference;
  difference.reserve(a.size * b.size);
  for (const Vector3& pa : a) {
    for (const Vector3& pb : b) {
      difference.push_back(pa - pb);
    }
  }
  const ConvexHull hull = convexHull(span(difference));
  Penetration best;
  bool have = false;
  const auto consider = [&](const Vector3& n) {
    const double h = differenceSupport(a, b, n);
    if (!have || h < best.depth) {
      best.depth = h;
      best.normal = n;
      have = true;
    }
  };
  switch (hull.dimension) {
    case 3:
      for (const auto& f : hull.faces) {
        const Vector3& p0 = hull.points[static_cast<std::size_t>(f[0])];
        const Vector3 n = (hull.points[static_cast<std::size_t>(f[1])] - p0)
                              .cross(hull.points[static_cast<std::size_t>(f[2])] - p0);
        const double norm = n.norm();
        if (norm > 0.0) {
          consider(n / norm);
        }
      }
      break;
    case 2:
      consider(hull.normal);
      consider(-hull.normal);
      break;
    case 1: {
      const Vector3& p0 = hull.points.front();
      const Vector3 off_line = p0 - p0.dot(hull.direction) * hull.direction;
      const double norm = off_line.norm();
      consider(norm > 0.0 ? Vector3(-off_line / norm) : perpendicular(hull.direction));
      break;
    }
    default: {
      const Vector3& p0 = hull.points.front();
      const double norm = p0.norm();
      consider(norm > 0.0 ? Vector3(-p0 / norm) : Vector3::UnitX());
      break;
    }
  }
  if (!have) {
    consider(Vector3::UnitX());
  }
  return best;
}

namespace {

struct HullFace {
  std::array<int, 3> v{};
  Vector3 normal{Vector3::Zero()};  // unit, outward
  double offset{0.0};               // normal . p on the face
  bool alive{true};
};

// Face (i, j, k) oriented so that `interior` lies behind it.
HullFace makeFace(const Points& p, int i, int j, int k, const Vector3& interior) {
  HullFace f;
  f.v = {i, j, k};
  const Vector3& a = p[static_cast<std::size_t>(i)];
  Vector3 n = (p[static_cast<std::size_t>(j)] - a).cross(p[static_cast<std::size_t>(k)] - a);
  if (n.dot(interior - a) > 0.0) {
    std::swap(f.v[1], f.v[2]);
    n = -n;
  }
  const double norm = n.norm();
  f.normal = norm > 0.0 ? Vector3(n / norm) : Vector3::Zero();
  f.offset = f.normal.dot(a);
  return f;
}

std::vector<int> polygon2d(const Points& p, const Vector3& origin, const Vector3& u,
                           const Vector3& w) {
  struct Projected {
    double x;
    double y;
    int index;
  };
  std::vector<Projected> q;
  q.reserve(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vector3 r = p[k] - origin;
    q.push_back({u.dot(r), w.dot(r), static_cast<int>(k)});
  }
  std::sort(q.begin(), q.end(), [](const Projected& l, const Projected& r) {
    return l.x < r.x || (l.x == r.x && (l.y < r.y || (l.y == r.y && l.index < r.index)));
  });
  const auto cross = [](const Projected& o, const Projected& a, const Projected& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  };
  std::vector<Projected> chain(2 * q.size());
  std::size_t k = 0;
  for (const Projected& point : q) {
    while (k >= 2 && cross(chain[k - 2], chain[k - 1], point) <= 0.0) {
      --k;
    }
    chain[k++] = point;
  }
  const std::size_t lower = k + 1;
  for (std::size_t i = q.size() - 1; i-- > 0;) {
    while (k >= lower && cross(chain[k - 2], chain[k - 1], q[i]) <= 0.0) {
      --k;
    }
    chain[k++] = q[i];
  }
  std::vector<int> out;
  for (std::size_t i = 0; i + 1 < k; ++i) {
    out.push_back(chain[i].index);
  }
  return out;
}

}  // namespace

ConvexHull convexHull(PointSpan input) {
  ConvexHull hull;
  hull.points.assign(input.begin(), input.end());
  std::sort(hull.points.begin(), hull.points.end(), lexLess);
  hull.points.erase(std::unique(hull.points.begin(), hull.points.end()), hull.points.end());
  const Points& p = hull.points;
  if (p.empty()) {
    return hull;
  }
  Vector3 lo = p.front();
  Vector3 hi = p.front();
  for (const Vector3& x : p) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  const double tolerance = kHullRelTol * (hi - lo).maxCoeff();
  const Vector3& p0 = p.front();

  const auto arg_max = [&p](const auto& score) {
    std::size_t best = 0;
    double best_score = -1.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      const double value = score(p[k]);
      if (value > best_score) {
        best_score = value;
        best = k;
      }
    }
    return std::make_pair(best, best_score);
  };

  const auto [i1, d1] = arg_max([&](const Vector3& x) { return (x - p0).norm(); });
  if (!(d1 > tolerance)) {
    hull.dimension = 0;
    return hull;
  }
  const Vector3 dir = (p[i1] - p0) / d1;
  const auto [i2, d2] = arg_max([&](const Vector3& x) { return (x - p0).cross(dir).norm(); });
  if (!(d2 > tolerance)) {
    hull.dimension = 1;
    hull.direction = dir;
    return hull;
  }
  const Vector3 normal = (p[i1] - p0).cross(p[i2] - p0).normalized();
  const auto [i3, d3] = arg_max([&](const Vector3& x) { return std::abs(normal.dot(x - p0)); });
  if (!(d3 > tolerance)) {
    hull.dimension = 2;
    hull.normal = normal;
    hull.polygon = polygon2d(p, p0, dir, normal.cross(dir));
    return hull;
  }
  hull.dimension = 3;

  const int a = 0;
  const int b = static_cast<int>(i1);
  const int c = static_cast<int>(i2);
  const int d = static_cast<int>(i3);
  const Vector3 interior = 0.25 * (p0 + p[i1] + p[i2] + p[i3]);
  std::vector<HullFace> faces{makeFace(p, a, b, c, interior), makeFace(p, a, b, d, interior),
                              makeFace(p, a, c, d, interior), makeFace(p, b, c, d, interior)};
  std::vector<std::size_t> visible;
  std::vector<std::pair<int, int>> edges;
  // Farthest points first: later, nearer points then mostly fall inside and cost one scan.
  std::vector<std::pair<double, int>> order;
  order.reserve(p.size());
  for (int k = 0; k < static_cast<int>(p.size()); ++k) {
    if (k != a && k != b && k != c && k != d) {
      order.emplace_back(-(p[static_cast<std::size_t>(k)] - interior).squaredNorm(), k);
    }
  }
  std::sort(order.begin(), order.end());
  for (const auto& [key, k] : order) {
    const Vector3& x = p[static_cast<std::size_t>(k)];
    visible.clear();
    for (std::size_t f = 0; f < faces.size(); ++f) {
      if (faces[f].alive && faces[f].normal.dot(x) - faces[f].offset > tolerance) {
        visible.push_back(f);
      }
    }
    if (visible.empty()) {
      continue;
    }
    edges.clear();
    for (const std::size_t f : visible) {
      const auto& v = faces[f].v;
      edges.emplace_back(v[0], v[1]);
      edges.emplace_back(v[1], v[2]);
      edges.emplace_back(v[2], v[0]);
      faces[f].alive = false;
    }
    for (const auto& e : edges) {
      const bool shared =
          std::find(edges.begin(), edges.end(), std::make_pair(e.second, e.first)) != edges.end();
      if (!shared) {
        faces.push_back(makeFace(p, e.first, e.second, k, interior));
      }
    }
    faces.erase(
        std::remove_if(faces.begin(), faces.end(), [](const HullFace& f) { return !f.alive; }),
        faces.end());
  }
  for (const HullFace& f : faces) {
    if (f.alive) {
      hull.faces.push_back(f.v);
    }
  }
  return hull;
}

NearestPoints nearestPointsByHull(PointSpan a, PointSpan b) {
  std::vector<Vertex> difference;
  difference.reserve(a.size * b.size);
  for (const Vector3& pa : a) {
    for (const Vector3& pb : b) {
      difference.push_back({pa, pb, pa - pb});
    }
  }
  std::vector<std::size_t> order(difference.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    order[k] = k;
  }
  const auto w_less = [&difference](std::size_t i, std::size_t j) {
    const int c = lexCompare(difference[i].w, difference[j].w);
    return c < 0 || (c == 0 && i < j);
  };
  std::sort(order.begin(), order.end(), w_less);
  Points w;
  w.reserve(order.size());
  for (const std::size_t k : order) {
    w.push_back(difference[k].w);
  }
  const ConvexHull hull = convexHull(span(w));
  // The first Minkowski-difference vertex with value x (any of equal values will do).
  const auto vertex_of = [&](const Vector3& x) -> const Vertex& {
    const auto it = std::lower_bound(
        order.begin(), order.end(), x,
        [&](std::size_t k, const Vector3& value) { return lexLess(difference[k].w, value); });
    return difference[*it];
  };

  Simplex best;
  SubSimplex best_sub;
  bool have = false;
  const auto consider = [&](std::initializer_list<int> indices) {
    Simplex s;
    for (const int i : indices) {
      s.v[static_cast<std::size_t>(s.size++)] = vertex_of(hull.points[static_cast<std::size_t>(i)]);
    }
    const SubSimplex r = s.size == 1   ? single(s.v.data(), 0)
                         : s.size == 2 ? segment(s.v.data(), 0, 1)
                                       : triangle(s.v.data(), 0, 1, 2);
    if (!have || r.point.squaredNorm() < best_sub.point.squaredNorm()) {
      best = s;
      best_sub = r;
      have = true;
    }
  };
  bool inside = hull.dimension == 3;
  switch (hull.dimension) {
    case 3:
      for (const auto& f : hull.faces) {
        const Vector3& p0 = hull.points[static_cast<std::size_t>(f[0])];
        const Vector3 n = (hull.points[static_cast<std::size_t>(f[1])] - p0)
                              .cross(hull.points[static_cast<std::size_t>(f[2])] - p0);
        inside = inside && n.dot(p0) >= 0.0;
        consider({f[0], f[1], f[2]});
      }
      break;
    case 2:
      for (std::size_t k = 1; k + 1 < hull.polygon.size(); ++k) {
        consider({hull.polygon[0], hull.polygon[k], hull.polygon[k + 1]});
      }
      break;
    case 1: {
      int lo = 0;
      int hi = 0;
      for (int k = 1; k < static_cast<int>(hull.points.size()); ++k) {
        const double t = hull.direction.dot(hull.points[static_cast<std::size_t>(k)]);
        lo = t < hull.direction.dot(hull.points[static_cast<std::size_t>(lo)]) ? k : lo;
        hi = t > hull.direction.dot(hull.points[static_cast<std::size_t>(hi)]) ? k : hi;
      }
      consider({lo, hi});
      break;
    }
    default:
      consider({0});
      break;
  }
  NearestPoints out;
  out.converged = true;
  if (inside) {
    // A common point: the origin's weights in a tetrahedron of the fan from the first hull
    // vertex (the lexicographically smallest point is always one).
    for (const auto& f : hull.faces) {
      if (f[0] == 0 || f[1] == 0 || f[2] == 0) {
        continue;
      }
      Simplex s;
      s.size = 4;
      s.v[0] = vertex_of(hull.points[0]);
      for (std::size_t k = 0; k < 3; ++k) {
        s.v[k + 1] = vertex_of(hull.points[static_cast<std::size_t>(f[k])]);
      }
      const SubSimplex r = tetrahedron(s.v.data());
      if (r.contains_origin) {
        best = s;
        best_sub = r;
        break;
      }
    }
  }
  Simplex reduced;
  reduced.size = best_sub.size;
  for (std::size_t k = 0; k < static_cast<std::size_t>(best_sub.size); ++k) {
    reduced.v[k] = best.v[static_cast<std::size_t>(best_sub.index[k])];
    reduced.lambda[k] = best_sub.lambda[k];
  }
  closestPoints(reduced, out.closest_a, out.closest_b);
  double wmax2 = 0.0;
  for (const Vector3& x : w) {
    wmax2 = std::max(wmax2, x.squaredNorm());
  }
  out.distance = (out.closest_a - out.closest_b).norm();
  const double zero = kZeroRel * std::max(std::sqrt(wmax2), dataScale(bounds(a), bounds(b)));
  out.intersecting = inside || out.distance <= zero;
  if (out.intersecting) {
    out.distance = 0.0;
    out.closest_b = out.closest_a;
  }
  return out;
}

}  // namespace mrnav::collision::detail
