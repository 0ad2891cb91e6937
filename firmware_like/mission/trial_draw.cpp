#include "mission/trial_draw.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "campaign/trial_set.hpp"

namespace labmm::firmware::mission {

namespace world = drivers::sim::world;

namespace {

struct Rect {  // an oriented rectangle in the table's plane
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  double half_x = 0.0;
  double half_y = 0.0;
};

std::array<std::array<double, 2>, 4> corners(const Rect& r) {
  const double c = std::cos(r.yaw), s = std::sin(r.yaw);
  std::array<std::array<double, 2>, 4> out{};
  const std::array<std::array<double, 2>, 4> local{
      {{-r.half_x, -r.half_y}, {r.half_x, -r.half_y}, {r.half_x, r.half_y}, {-r.half_x, r.half_y}}};
  for (std::size_t i = 0; i < 4; ++i) {
    out[i] = {r.x + c * local[i][0] - s * local[i][1], r.y + s * local[i][0] + c * local[i][1]};
  }
  return out;
}

// Separating-axis test of two rectangles: the largest gap along their four edge normals
// (negative: the overlap along the axis where it is smallest).
double gap(const Rect& a, const Rect& b) {
  const auto ca = corners(a);
  const auto cb = corners(b);
  double best = -std::numeric_limits<double>::infinity();
  for (const double yaw :
       {a.yaw, a.yaw + 0.5 * std::numbers::pi, b.yaw, b.yaw + 0.5 * std::numbers::pi}) {
    const double ux = std::cos(yaw), uy = std::sin(yaw);
    double a0 = std::numeric_limits<double>::infinity(), a1 = -a0, b0 = a0, b1 = -a0;
    for (std::size_t i = 0; i < 4; ++i) {
      const double pa = ca[i][0] * ux + ca[i][1] * uy;
      const double pb = cb[i][0] * ux + cb[i][1] * uy;
      a0 = std::min(a0, pa);
      a1 = std::max(a1, pa);
      b0 = std::min(b0, pb);
      b1 = std::max(b1, pb);
    }
    best = std::max(best, std::max(b0 - a1, a0 - b1));
  }
  return best;
}

}  // namespace

double book_instrument_gap_m(const world::Scenario& sc) {
  const world::ObjectSpec& o = sc.object;
  const Rect book{o.x_m, o.y_m, o.yaw_rad, 0.5 * o.width_m, 0.5 * o.height_m};
  const double book_z0 = sc.table.height_m;
  const double book_z1 = book_z0 + o.thickness_m;
  double nearest = std::numeric_limits<double>::infinity();
  for (const world::BoxSpec& b : sc.instruments) {
    const double z0 = b.z_m - 0.5 * b.size_z_m, z1 = b.z_m + 0.5 * b.size_z_m;
    if (z1 <= book_z0 || z0 >= book_z1) continue;  // above or below the book: no contact
    nearest =
        std::min(nearest, gap(book, {b.x_m, b.y_m, b.yaw_rad, 0.5 * b.size_x_m, 0.5 * b.size_y_m}));
  }
  return nearest;
}

bool object_absent_trial(std::uint64_t seed) {
  return campaign::splitmix64(seed ^ 0xAB5E'7B00'C0FF'EE11ULL) % kAbsentTrialPeriod == 0;
}

DrawnTrial draw_possible_trial(const world::Scenario& base, std::uint64_t seed) {
  for (int k = 0; k <= kMaxTrialRedraws; ++k) {
    const std::uint64_t s =
        k == 0 ? seed : campaign::splitmix64(seed + static_cast<std::uint64_t>(k));
    world::Scenario sc = world::sample_trial(base, s);
    if (book_instrument_gap_m(sc) >= kBookInstrumentClearanceM) return {std::move(sc), k};
  }
  throw std::runtime_error("scenario.randomization: no draw in " +
                           std::to_string(kMaxTrialRedraws + 1) +
                           " leaves the book clear of the instruments");
}

}  // namespace labmm::firmware::mission
