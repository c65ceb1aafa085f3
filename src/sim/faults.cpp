// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/sim/faults.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "gvdtg/common/error.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"

namespace gvdtg::sim {
namespace {

struct NamedFault {
  const char* name;
  Fault fault;
};
constexpr NamedFault kFaultNames[] = {{"dropouts", Fault::Dropouts},
                                      {"slow-maps", Fault::SlowMaps},
                                      {"movers", Fault::Movers},
                                      {"doors", Fault::Doors},
                                      {"pose-drift", Fault::PoseDrift}};

std::string knownFaults() {
  std::string s;
  for (const NamedFault& n : kFaultNames) s += std::string(s.empty() ? "" : ", ") + n.name;
  return s + ", all";
}

}  // namespace

FaultSet parseFaults(const std::string& text) {
  FaultSet out = 0;
  std::size_t from = 0;
  while (from <= text.size() && !text.empty()) {
    const std::size_t comma = std::min(text.find(',', from), text.size());
    const std::string name = text.substr(from, comma - from);
    from = comma + 1;
    if (name == "all") {
      out |= kAllFaults;
      continue;
    }
    bool found = false;
    for (const NamedFault& n : kFaultNames) {
      if (name == n.name) {
        out |= static_cast<unsigned>(n.fault);
        found = true;
      }
    }
    if (!found) {
      throw InvalidParamsError("unknown fault '" + name + "' (known: " + knownFaults() + ")");
    }
  }
  return out;
}

std::string faultNames(FaultSet set) {
  std::string s;
  for (const NamedFault& n : kFaultNames) {
    if (hasFault(set, n.fault)) s += std::string(s.empty() ? "" : ",") + n.name;
  }
  return s;
}

FaultRng FaultRng::forFault(std::uint64_t seed, Fault f) {
  // One splitmix step over seed and class keeps seeds 1, 2, 3 of one class far apart.
  FaultRng mix(seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(f) * 0xD1B54A32D192ED03ull);
  return FaultRng(mix.next());
}

std::uint64_t FaultRng::next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double FaultRng::uniform() {
  return static_cast<double>(next() >> 11) * 0x1.0p-53;
}

double FaultRng::exponential(double mean) {
  return -mean * std::log1p(-uniform());
}

double FaultRng::normal() {
  const double u1 = 1.0 - uniform();  // in (0, 1]: the log stays finite
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

// ---- dropouts ----

ScanDropouts::ScanDropouts(const FaultParams& p, std::uint64_t seed)
    : p_(p), rng_(FaultRng::forFault(seed, Fault::Dropouts)) {
  loss_start_ =
      p_.dropout_rate_hz > 0.0 ? rng_.exponential(1.0 / p_.dropout_rate_hz) : std::numeric_limits<double>::infinity();
  loss_end_ = loss_start_ + p_.dropout_max_s * (1.0 - rng_.uniform());
}

bool ScanDropouts::lost(double t_s) {
  // At least a second of scans between two losses, so that no two merge into one longer than
  // dropout_max_s.
  constexpr double kMinGapS = 1.0;
  while (t_s >= loss_end_) {
    loss_start_ = loss_end_ + std::max(kMinGapS, rng_.exponential(1.0 / p_.dropout_rate_hz));
    loss_end_ = loss_start_ + p_.dropout_max_s * (1.0 - rng_.uniform());
  }
  return t_s >= loss_start_;
}

int ScanDropouts::addSpuriousReturns(Scan& scan) {
  int n = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    // One draw per beam whatever the scene, so the stream does not depend on it.
    if (rng_.uniform() >= p_.spurious_probability) continue;
    const double r = rng_.uniform(scan.range_min, std::max(scan.range_min, p_.spurious_max_range_m));
    if (std::isfinite(scan.ranges[i]) && r >= scan.ranges[i]) continue;
    scan.ranges[i] = static_cast<float>(r);
    scan.hit[i] = 1;
    ++n;
  }
  return n;
}

std::vector<std::uint8_t> placeGlass(const OccupancyGrid& truth, const FaultParams& p, std::uint64_t seed) {
  FaultRng rng(FaultRng::forFault(seed, Fault::Dropouts).next());
  std::vector<std::uint8_t> glass(truth.size(), 0);
  auto free = [&](int x, int y) { return truth.inBounds(x, y) && truth(x, y) == CellState::Free; };
  constexpr int kDx[4] = {1, -1, 0, 0};
  constexpr int kDy[4] = {0, 0, 1, -1};
  struct Face {
    int x, y, side;  // a wall cell and the side (0..3) its Free neighbour lies on
  };
  std::vector<Face> faces;
  for (int y = 0; y < truth.height(); ++y) {
    for (int x = 0; x < truth.width(); ++x) {
      if (truth(x, y) != CellState::Occupied) continue;
      for (int s = 0; s < 4; ++s) {
        if (free(x + kDx[s], y + kDy[s])) faces.push_back({x, y, s});
      }
    }
  }
  if (faces.empty()) return glass;
  const int half = std::max(1, static_cast<int>(std::lround(0.5 * p.glass_panel_length_m / truth.resolution())));
  for (int k = 0; k < p.glass_panels; ++k) {
    const Face f = faces[static_cast<std::size_t>(rng.uniform() * static_cast<double>(faces.size()))];
    // Along the face: perpendicular to the side the free cell is on.
    const int ax = kDy[f.side] != 0 ? 1 : 0;
    const int ay = kDx[f.side] != 0 ? 1 : 0;
    for (const int dir : {1, -1}) {
      for (int j = dir == 1 ? 0 : 1; j <= half; ++j) {
        const int x = f.x + dir * j * ax;
        const int y = f.y + dir * j * ay;
        if (!truth.inBounds(x, y) || truth(x, y) != CellState::Occupied || !free(x + kDx[f.side], y + kDy[f.side])) {
          break;
        }
        glass[truth.index(x, y)] = 1;
      }
    }
  }
  return glass;
}

// ---- movers ----

Crowd::Crowd(const OccupancyGrid& truth, const FaultParams& p, std::uint64_t seed, Point2 robot)
    : truth_(truth), p_(p), rng_(FaultRng::forFault(seed, Fault::Movers)) {
  blocked_ = inflate(truth_, p_.mover_radius_m, /*unknown_blocks=*/true);
  for (int i = 0; i < p_.mover_count; ++i) {
    CellIndex c;
    if (!randomCell(c, robot, p_.mover_start_clear_m)) break;
    disks_.push_back({truth_.cellToWorld(c), p_.mover_radius_m});
    Walker w;
    w.speed = rng_.uniform(p_.mover_speed_min_mps, p_.mover_speed_max_mps);
    walkers_.push_back(w);
  }
  for (std::size_t i = 0; i < walkers_.size(); ++i) newGoal(i);
}

bool Crowd::randomCell(CellIndex& out, Point2 away_from, double clear_m) {
  // Rejection sampling; a map whose free space is this scarce for a person gets fewer movers.
  for (int attempt = 0; attempt < 2000; ++attempt) {
    const int x = static_cast<int>(rng_.uniform() * truth_.width());
    const int y = static_cast<int>(rng_.uniform() * truth_.height());
    if (blocked_[truth_.index(x, y)]) continue;
    if (distance(truth_.cellToWorld({x, y}), away_from) < clear_m) continue;
    out = {x, y};
    return true;
  }
  return false;
}

std::vector<Point2> Crowd::pathTo(Point2 from, CellIndex goal) const {
  const Passable passable = passableFromMask(truth_, blocked_);
  const auto s = nearestPassable(truth_, truth_.worldToCell(from), passable, 4);
  if (!s) return {};
  const GridPath path = aStar(truth_, *s, goal, passable);
  if (!path.found()) return {};
  return toWorld(truth_, shortcutPath(path.cells, passable));
}

void Crowd::newGoal(std::size_t i) {
  Walker& w = walkers_[i];
  w.path.clear();
  w.next = 0;
  CellIndex goal;
  if (randomCell(goal, disks_[i].c, 1.0)) w.path = pathTo(disks_[i].c, goal);
  // No way there: stand a while and draw another.
  if (w.path.empty()) w.pause_left = 1.0;
}

void Crowd::step(double dt_s, const std::function<bool(Point2, double)>& blocked) {
  for (std::size_t i = 0; i < walkers_.size(); ++i) {
    Walker& w = walkers_[i];
    Disk& d = disks_[i];
    if (w.pause_left > 0.0) {
      w.pause_left -= dt_s;
      if (w.pause_left <= 0.0 && w.next >= w.path.size()) newGoal(i);
      continue;
    }
    double left = w.speed * dt_s;
    Point2 p = d.c;
    while (left > 0.0 && w.next < w.path.size()) {
      const Point2 q = w.path[w.next];
      const double gap = distance(p, q);
      if (gap <= left) {
        p = q;
        left -= gap;
        ++w.next;
      } else {
        p = {p.x + (q.x - p.x) * left / gap, p.y + (q.y - p.y) * left / gap};
        left = 0.0;
      }
    }
    if (blocked && blocked(p, d.r)) {
      // A door closed across the way: turn back later, elsewhere.
      w.path.clear();
      w.next = 0;
      w.pause_left = rng_.uniform(0.5, 0.5 + p_.mover_pause_max_s);
      continue;
    }
    d.c = p;
    if (w.next >= w.path.size()) w.pause_left = std::max(dt_s, rng_.uniform(0.0, p_.mover_pause_max_s));
  }
}

MoverTouch moverTouch(Point2 from, Point2 to, double radius_m, const Disk& d) {
  MoverTouch out;
  out.overlaps = distance(to, d.c) < radius_m + d.r;
  out.towards = (to.x - from.x) * (d.c.x - from.x) + (to.y - from.y) * (d.c.y - from.y) > 0.0;
  return out;
}

// ---- doors ----

std::vector<std::size_t> doorCells(const OccupancyGrid& truth, const DoorSpan& door) {
  const double len = distance(door.a, door.b);
  std::vector<std::size_t> out;
  if (!(len > 0.0)) return out;
  const double res = truth.resolution();
  const double ux = (door.b.x - door.a.x) / len, uy = (door.b.y - door.a.y) / len;
  // A quarter cell either side of the line: one cell when it runs through cell centres, both
  // neighbours when it runs on their shared edge.
  const double nx = -uy * 0.25 * res, ny = ux * 0.25 * res;
  const int n = static_cast<int>(std::ceil(len / (0.25 * res)));
  for (int i = 0; i <= n; ++i) {
    // Ends pulled in by a hair: they lie on the edges of the wall cells beside the opening.
    const double t = std::clamp(len * i / n, 1e-6, len - 1e-6);
    const Point2 p{door.a.x + ux * t, door.a.y + uy * t};
    for (const double side : {1.0, -1.0}) {
      const CellIndex c = truth.worldToCell({p.x + side * nx, p.y + side * ny});
      if (truth.inBounds(c) && truth(c.x, c.y) == CellState::Free) out.push_back(truth.index(c.x, c.y));
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

DoorSchedule::DoorSchedule(const OccupancyGrid& truth, const std::vector<DoorSpan>& doors, const FaultParams& p,
                           std::uint64_t seed, double horizon_s)
    : p_(p), rng_(FaultRng::forFault(seed, Fault::Doors)) {
  for (const DoorSpan& span : doors) {
    // Both draws for every door, so one door's fate does not shift the next one's.
    const bool closes = rng_.uniform() < p_.door_share;
    const double first = rng_.exponential(p_.door_mean_open_s);
    if (!closes || first > horizon_s) continue;
    Door d;
    d.span = span;
    d.cells = doorCells(truth, span);
    if (d.cells.empty()) continue;
    d.centre = {0.5 * (span.a.x + span.b.x), 0.5 * (span.a.y + span.b.y)};
    d.half_length = 0.5 * distance(span.a, span.b);
    d.next_change = first;
    doors_.push_back(std::move(d));
  }
}

OccupancyGrid DoorSchedule::closedWorld(const OccupancyGrid& truth) const {
  OccupancyGrid out = truth;
  for (const Door& d : doors_) {
    for (const std::size_t i : d.cells) out[i] = CellState::Occupied;
  }
  return out;
}

std::vector<DoorSpan> DoorSchedule::closedSpans() const {
  std::vector<DoorSpan> out;
  for (const Door& d : doors_) {
    if (d.closed) out.push_back(d.span);
  }
  return out;
}

bool DoorSchedule::update(double t_s, OccupancyGrid& world, const std::vector<Disk>& keep_clear) {
  bool changed = false;
  for (Door& d : doors_) {
    if (t_s < d.next_change) continue;
    if (d.closed) {
      for (const std::size_t i : d.cells) world[i] = CellState::Free;
      d.closed = false;
      d.next_change = t_s + rng_.exponential(p_.door_mean_open_s);
      changed = true;
      continue;
    }
    const bool near = std::any_of(keep_clear.begin(), keep_clear.end(), [&](const Disk& k) {
      return distance(k.c, d.centre) < d.half_length + k.r + p_.door_keep_clear_m;
    });
    if (near) continue;
    for (const std::size_t i : d.cells) world[i] = CellState::Occupied;
    d.closed = true;
    ++closings_;
    d.next_change = t_s + rng_.exponential(p_.door_mean_closed_s);
    changed = true;
  }
  return changed;
}

// ---- pose drift ----

namespace {
double nextEvent(FaultRng& rng, double rate_hz, double after_s) {
  return rate_hz > 0.0 ? after_s + rng.exponential(1.0 / rate_hz) : std::numeric_limits<double>::infinity();
}
}  // namespace

PoseDrift::PoseDrift(const FaultParams& p, std::uint64_t seed, const Pose2& start)
    : p_(p), rng_(FaultRng::forFault(seed, Fault::PoseDrift)), estimate_(start) {
  next_correction_ = p_.drift_correction_period_s;
  next_jump_ = nextEvent(rng_, p_.drift_jump_rate_hz, 0.0);
}

void PoseDrift::move(const Pose2& before, const Pose2& after) {
  // The step in the robot frame of `before`, as odometry measures it.
  const double dxw = after.x - before.x, dyw = after.y - before.y;
  const double c = std::cos(before.yaw), s = std::sin(before.yaw);
  double fwd = c * dxw + s * dyw;
  double side = -s * dxw + c * dyw;
  double turn = wrapAngle(after.yaw - before.yaw);
  const double d = std::hypot(fwd, side);
  // Three draws per step whatever the motion, so that the stream does not depend on it.
  const double n_fwd = rng_.normal(), n_side = rng_.normal(), n_turn = rng_.normal();
  const double sd = std::sqrt(d);
  fwd += p_.drift_translation_m_per_sqrt_m * sd * n_fwd;
  side += 0.5 * p_.drift_translation_m_per_sqrt_m * sd * n_side;
  turn +=
      (p_.drift_heading_rad_per_sqrt_m * sd + p_.drift_heading_rad_per_sqrt_rad * std::sqrt(std::abs(turn))) * n_turn;
  // The same step applied in the estimate's own frame.
  const double ce = std::cos(estimate_.yaw), se = std::sin(estimate_.yaw);
  estimate_.x += ce * fwd - se * side;
  estimate_.y += se * fwd + ce * side;
  estimate_.yaw = wrapAngle(estimate_.yaw + turn);
}

bool PoseDrift::update(double t_s, const Pose2& truth) {
  if (t_s >= next_jump_) {
    const double dir = rng_.uniform(-M_PI, M_PI);
    const double sign = rng_.uniform() < 0.5 ? -1.0 : 1.0;
    estimate_.x += p_.drift_jump_m * std::cos(dir);
    estimate_.y += p_.drift_jump_m * std::sin(dir);
    estimate_.yaw = wrapAngle(estimate_.yaw + sign * p_.drift_jump_rad);
    next_jump_ = nextEvent(rng_, p_.drift_jump_rate_hz, t_s);
    ++jumps_;
  }
  if (t_s < next_correction_) return false;
  estimate_ = truth;
  next_correction_ += p_.drift_correction_period_s;
  ++corrections_;
  return true;
}

}  // namespace gvdtg::sim
