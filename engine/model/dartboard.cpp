#include "model/dartboard.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>

namespace dartcatch::model {
namespace {

constexpr double kSegmentWidth = 2.0 * std::numbers::pi / kNumSegments;  // Δ = 18°

/// Centroid radius of an annular sector r1 ≤ r < r2 of opening angle delta.
double sector_centroid(double r1, double r2, double delta) {
  const double half = 0.5 * delta;
  const double sinc = half > 0.0 ? std::sin(half) / half : 1.0;
  return 2.0 / 3.0 * (r2 * r2 * r2 - r1 * r1 * r1) / (r2 * r2 - r1 * r1) * sinc;
}

}  // namespace

BoardParams parse_board_params(const ConfigNode& node) {
  BoardParams p{};
  const ConfigNode r = node.child("radii");
  p.inner_bull_radius = r.number("inner_bull", 1e-4, 1.0, "m");
  p.outer_bull_radius = r.number("outer_bull", 1e-4, 1.0, "m");
  p.triple_inner_radius = r.number("triple_inner", 1e-4, 1.0, "m");
  p.triple_outer_radius = r.number("triple_outer", 1e-4, 1.0, "m");
  p.double_inner_radius = r.number("double_inner", 1e-4, 1.0, "m");
  p.double_outer_radius = r.number("double_outer", 1e-4, 1.0, "m");
  p.face_radius = r.number("face", 1e-4, 1.0, "m");
  r.reject_unknown_keys();
  const std::array<std::pair<const char*, double>, 7> order{{
      {"inner_bull", p.inner_bull_radius},
      {"outer_bull", p.outer_bull_radius},
      {"triple_inner", p.triple_inner_radius},
      {"triple_outer", p.triple_outer_radius},
      {"double_inner", p.double_inner_radius},
      {"double_outer", p.double_outer_radius},
      {"face", p.face_radius},
  }};
  for (std::size_t i = 1; i < order.size(); ++i) {
    if (!(order[i].second > order[i - 1].second)) {
      throw r.error(order[i].first, std::string("must be larger than radii.") + order[i - 1].first);
    }
  }
  const std::vector<double> seg = node.numbers("segments", kNumSegments, kNumSegments, 1, 20, "1");
  std::array<bool, kNumSegments + 1> seen{};
  for (std::size_t i = 0; i < seg.size(); ++i) {
    const int n = static_cast<int>(seg[i]);
    if (static_cast<double>(n) != seg[i] || seen[static_cast<std::size_t>(n)]) {
      throw node.error("segments", "must list each number 1…20 exactly once");
    }
    seen[static_cast<std::size_t>(n)] = true;
    p.segments[i] = n;
  }
  p.surface_z = node.number("surface_z", -1.0, 1.0, "m");
  {
    const std::vector<ConfigNode> markers = node.list("markers", 0, kMaxBoardMarkers);
    if (markers.size() == 1 || markers.size() == 2) {
      throw node.error("markers", "needs none or at least 3 markers (a pose needs 3 points)");
    }
    for (std::size_t i = 0; i < markers.size(); ++i) {
      const Vec2 b(markers[i].number("x", -1.0, 1.0, "m"), markers[i].number("y", -1.0, 1.0, "m"));
      markers[i].reject_unknown_keys();
      if (b.norm() < p.double_outer_radius) {
        throw markers[i].error("x", "a board marker must sit outside the scoring area");
      }
      for (std::size_t j = 0; j < i; ++j) {
        if ((p.markers[j] - b).norm() < 0.02) {
          throw markers[i].error("x", "board markers must be at least 20 mm apart");
        }
      }
      p.markers[i] = b;
    }
    p.marker_count = static_cast<int>(markers.size());
  }
  // Where the board sits on the end effector (written by `calibrate board`). Optional, on the
  // centre without: configurations and throw logs from before commissioning have none.
  if (node.has("mount")) {
    const ConfigNode m = node.child("mount");
    p.mount_offset = m.vector<2>("offset", -0.05, 0.05, "m");
    p.mount_angle = m.number("angle", -0.1, 0.1, "rad");
    m.reject_unknown_keys();
  }
  node.reject_unknown_keys();
  return p;
}

Dartboard::Dartboard(const BoardParams& params) : p_(params) {
  for (int i = 0; i < kNumSegments; ++i) {
    index_of_number_[static_cast<std::size_t>(p_.segments[static_cast<std::size_t>(i)])] = i;
  }
}

TargetArea Dartboard::area_at(const Vec2& p) const {
  const double r = p.norm();
  if (!(r < p_.face_radius)) return {Ring::kOffBoard, 0};  // also catches NaN
  if (r < p_.inner_bull_radius) return {Ring::kBull, 0};
  if (r < p_.outer_bull_radius) return {Ring::kOuterBull, 0};
  if (r >= p_.double_outer_radius) return {Ring::kMiss, 0};
  // Clockwise angle from 12 o'clock β = −φ (φ of ERRATA Eq. 6.49); segment k spans
  // [k·Δ − Δ/2, k·Δ + Δ/2) in β.
  const double beta = -std::atan2(-p.x(), p.y());
  int k = static_cast<int>(std::floor((beta + 0.5 * kSegmentWidth) / kSegmentWidth));
  k = ((k % kNumSegments) + kNumSegments) % kNumSegments;
  const int n = p_.segments[static_cast<std::size_t>(k)];
  if (r < p_.triple_inner_radius) return {Ring::kInnerSingle, n};
  if (r < p_.triple_outer_radius) return {Ring::kTriple, n};
  if (r < p_.double_inner_radius) return {Ring::kOuterSingle, n};
  return {Ring::kDouble, n};
}

std::array<double, 2> Dartboard::ring_radii(Ring ring) const {
  switch (ring) {
    case Ring::kBull:
      return {0.0, p_.inner_bull_radius};
    case Ring::kOuterBull:
      return {p_.inner_bull_radius, p_.outer_bull_radius};
    case Ring::kInnerSingle:
      return {p_.outer_bull_radius, p_.triple_inner_radius};
    case Ring::kTriple:
      return {p_.triple_inner_radius, p_.triple_outer_radius};
    case Ring::kOuterSingle:
      return {p_.triple_outer_radius, p_.double_inner_radius};
    case Ring::kDouble:
      return {p_.double_inner_radius, p_.double_outer_radius};
    case Ring::kMiss:
      return {p_.double_outer_radius, p_.face_radius};
    case Ring::kOffBoard:
      break;
  }
  return {p_.face_radius, std::numeric_limits<double>::infinity()};
}

double Dartboard::segment_angle(int number) const {
  if (number < 1 || number > kNumSegments) return 0.0;
  const int k = index_of_number_[static_cast<std::size_t>(number)];
  // Clockwise index k → φ = −k·Δ, wrapped to (−π, π].
  double phi = -k * kSegmentWidth;
  if (phi <= -std::numbers::pi) phi += 2.0 * std::numbers::pi;
  return phi;
}

TargetPoint Dartboard::target_point(const TargetArea& area) const {
  if (!is_target(area)) return {0.0, 0.0};
  const auto [r1, r2] = ring_radii(area.ring);
  switch (area.ring) {
    case Ring::kBull:
      return {0.0, 0.0};
    case Ring::kOuterBull:
      return {0.5 * (r1 + r2), 0.0};  // see header: not the centroid
    default:
      return {sector_centroid(r1, r2, kSegmentWidth), segment_angle(area.number)};
  }
}

Vec2 Dartboard::target_position(const TargetArea& area) const {
  const TargetPoint t = target_point(area);
  return Vec2(-t.r * std::sin(t.phi), t.r * std::cos(t.phi));
}

bool is_target(const TargetArea& area) {
  switch (area.ring) {
    case Ring::kBull:
    case Ring::kOuterBull:
      return area.number == 0;
    case Ring::kInnerSingle:
    case Ring::kTriple:
    case Ring::kOuterSingle:
    case Ring::kDouble:
      return area.number >= 1 && area.number <= kNumSegments;
    case Ring::kMiss:
    case Ring::kOffBoard:
      break;
  }
  return false;
}

int score(const TargetArea& area) {
  if (!is_target(area)) return 0;
  switch (area.ring) {
    case Ring::kBull:
      return 50;
    case Ring::kOuterBull:
      return 25;
    case Ring::kTriple:
      return 3 * area.number;
    case Ring::kDouble:
      return 2 * area.number;
    default:
      return area.number;
  }
}

std::array<TargetArea, kNumTargetAreas> all_target_areas() {
  std::array<TargetArea, kNumTargetAreas> out{};
  std::size_t i = 0;
  for (Ring ring : {Ring::kTriple, Ring::kDouble, Ring::kInnerSingle, Ring::kOuterSingle}) {
    for (int n = 1; n <= kNumSegments; ++n) out[i++] = {ring, n};
  }
  out[i++] = {Ring::kOuterBull, 0};
  out[i++] = {Ring::kBull, 0};
  return out;
}

std::string to_string(const TargetArea& area) {
  if (area.ring == Ring::kOffBoard) return "OFF";
  if (!is_target(area)) return "MISS";
  const std::string n = std::to_string(area.number);
  switch (area.ring) {
    case Ring::kBull:
      return "BULL";
    case Ring::kOuterBull:
      return "OB";
    case Ring::kTriple:
      return "T" + n;
    case Ring::kDouble:
      return "D" + n;
    case Ring::kInnerSingle:
      return "S" + n;
    case Ring::kOuterSingle:
      return "SO" + n;
    default:
      return "MISS";
  }
}

std::optional<TargetArea> parse_target(std::string_view name) {
  std::string s(name);
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  if (s == "BULL") return TargetArea{Ring::kBull, 0};
  if (s == "OB") return TargetArea{Ring::kOuterBull, 0};
  Ring ring;
  std::size_t prefix = 1;
  if (s.starts_with("SO")) {
    ring = Ring::kOuterSingle;
    prefix = 2;
  } else if (s.starts_with("S")) {
    ring = Ring::kInnerSingle;
  } else if (s.starts_with("T")) {
    ring = Ring::kTriple;
  } else if (s.starts_with("D")) {
    ring = Ring::kDouble;
  } else {
    return std::nullopt;
  }
  const std::string_view digits = std::string_view(s).substr(prefix);
  // Only canonical numbers: "1"…"20", no sign, no leading zero.
  if (digits.empty() || digits.size() > 2 || digits[0] == '0') return std::nullopt;
  int n = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
  if (ec != std::errc() || end != digits.data() + digits.size()) return std::nullopt;
  if (n < 1 || n > kNumSegments) return std::nullopt;
  return TargetArea{ring, n};
}

}  // namespace dartcatch::model
