#include "splines/piecewise_bezier.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace mrnav::splines {

PiecewiseBezier::PiecewiseBezier(std::vector<Bezier> pieces) {
  pieces_.reserve(pieces.size());
  start_times_.reserve(pieces.size());
  for (Bezier& piece : pieces) {
    start_times_.push_back(duration_);
    duration_ += piece.duration();
    pieces_.push_back(std::move(piece));
  }
}

std::pair<std::size_t, double> PiecewiseBezier::locate(double t) const {
  if (pieces_.empty()) {
    throw std::invalid_argument("PiecewiseBezier::locate: trajectory is empty");
  }
  if (std::isnan(t)) {
    throw std::invalid_argument("PiecewiseBezier::locate: time is NaN");
  }
  const double clamped = std::clamp(t, 0.0, duration_);
  // Last piece whose start time is <= t; a boundary time belongs to the later piece.
  const auto next = std::upper_bound(start_times_.begin(), start_times_.end(), clamped);
  const auto index = static_cast<std::size_t>(std::distance(start_times_.begin(), next)) - 1;
  const double local = std::clamp(clamped - start_times_[index], 0.0, pieces_[index].duration());
  return {index, local};
}

Vector3 PiecewiseBezier::eval(double t) const {
  const auto [index, local] = locate(t);
  return pieces_[index].eval(local);
}

Vector3 PiecewiseBezier::derivative(double t, int k) const {
  const auto [index, local] = locate(t);
  return pieces_[index].derivative(local, k);
}

double PiecewiseBezier::maxDerivativeNormBound(int k) const {
  double best = 0.0;
  for (const Bezier& piece : pieces_) {
    best = std::max(best, piece.maxDerivativeNormBound(k));
  }
  return best;
}

double PiecewiseBezier::continuityError(int degree) const {
  if (degree < 0) {
    throw std::invalid_argument("PiecewiseBezier::continuityError: degree must be >= 0, got " +
                                std::to_string(degree));
  }
  double worst = 0.0;
  for (std::size_t i = 0; i + 1 < pieces_.size(); ++i) {
    const Bezier& before = pieces_[i];
    const Bezier& after = pieces_[i + 1];
    for (int k = 0; k <= degree; ++k) {
      const Vector3 jump = before.derivative(before.duration(), k) - after.derivative(0.0, k);
      worst = std::max(worst, jump.norm());
    }
  }
  return worst;
}

void PiecewiseBezier::append(const Bezier& piece) {
  start_times_.push_back(duration_);
  duration_ += piece.duration();
  pieces_.push_back(piece);
}

PiecewiseBezier PiecewiseBezier::concatenated(const PiecewiseBezier& next) const {
  PiecewiseBezier result = *this;
  result.pieces_.reserve(pieces_.size() + next.pieces_.size());
  result.start_times_.reserve(pieces_.size() + next.pieces_.size());
  for (const Bezier& piece : next.pieces_) {
    result.append(piece);
  }
  return result;
}

PiecewiseBezier PiecewiseBezier::timeScaled(double factor) const {
  if (!(factor > 0.0) || !std::isfinite(factor)) {
    throw std::invalid_argument("PiecewiseBezier::timeScaled: factor must be finite and > 0, got " +
                                std::to_string(factor));
  }
  std::vector<Bezier> scaled;
  scaled.reserve(pieces_.size());
  for (const Bezier& piece : pieces_) {
    scaled.push_back(piece.timeScaled(factor));
  }
  return PiecewiseBezier(std::move(scaled));
}

PiecewiseBezier PiecewiseBezier::tail(double t) const {
  if (std::isnan(t)) {
    throw std::invalid_argument("PiecewiseBezier::tail: time is NaN");
  }
  if (pieces_.empty() || t >= duration_) {
    return PiecewiseBezier();
  }
  if (t <= 0.0) {
    return *this;
  }
  const auto [index, local] = locate(t);
  std::vector<Bezier> rest;
  rest.reserve(pieces_.size() - index);
  const Bezier& first = pieces_[index];
  if (local <= 0.0) {
    rest.push_back(first);
  } else if (local < first.duration()) {
    rest.push_back(first.split(local).second);
  }
  for (std::size_t i = index + 1; i < pieces_.size(); ++i) {
    rest.push_back(pieces_[i]);
  }
  return PiecewiseBezier(std::move(rest));
}

}  // namespace mrnav::splines
