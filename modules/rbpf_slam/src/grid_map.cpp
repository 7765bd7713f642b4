#include "slam/rbpf_slam/grid_map.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>

namespace slam::rbpf_slam {

GridMap::GridMap(double resolution) : resolution_(resolution) {
  if (!(resolution > 0)) throw std::invalid_argument("GridMap: resolution must be > 0");
}

void GridMap::reserve(int cx0, int cy0, int cx1, int cy1) {
  const int ax = cx0 >> kTileBits, ay = cy0 >> kTileBits, bx = cx1 >> kTileBits, by = cy1 >> kTileBits;
  if (ntx_ > 0 && ax >= tx0_ && ay >= ty0_ && bx < tx0_ + ntx_ && by < ty0_ + nty_) return;
  // Grow with a margin so a robot exploring does not regrow at every scan.
  constexpr int margin = 4;
  int nx0 = ax - margin, ny0 = ay - margin, nx1 = bx + margin + 1, ny1 = by + margin + 1;
  if (ntx_ > 0) {
    nx0 = std::min(nx0, tx0_);
    ny0 = std::min(ny0, ty0_);
    nx1 = std::max(nx1, tx0_ + ntx_);
    ny1 = std::max(ny1, ty0_ + nty_);
  }
  // A map of a building stays far below this; one beyond it comes from a
  // pose kilometres away (an odometry glitch), and would exhaust the memory.
  const double tiles = static_cast<double>(nx1 - nx0) * static_cast<double>(ny1 - ny0);
  if (tiles > kMaxTiles) {
    const double side = kTileSize * resolution_;
    throw std::length_error("the map would span " + std::to_string(std::lround((nx1 - nx0) * side)) + " x " +
                            std::to_string(std::lround((ny1 - ny0) * side)) +
                            " m: a pose is implausibly far away (an odometry glitch?)");
  }
  std::vector<std::shared_ptr<Tile>> grown(static_cast<std::size_t>(nx1 - nx0) * (ny1 - ny0));
  for (int y = 0; y < nty_; ++y)
    for (int x = 0; x < ntx_; ++x)
      grown[static_cast<std::size_t>(y + ty0_ - ny0) * (nx1 - nx0) + (x + tx0_ - nx0)] =
          std::move(tiles_[static_cast<std::size_t>(y) * ntx_ + x]);
  tiles_ = std::move(grown);
  tx0_ = nx0;
  ty0_ = ny0;
  ntx_ = nx1 - nx0;
  nty_ = ny1 - ny0;
}

GridMap::Tile& GridMap::mutable_tile(int tx, int ty) {
  auto& p = tiles_[static_cast<std::size_t>(ty) * ntx_ + tx];
  if (!p) {
    p = std::make_shared<Tile>();
    p->fill(0);
  } else if (p.use_count() > 1) {
    p = std::make_shared<Tile>(*p);  // copy on write
  }
  // use_count() is a relaxed read; the fence orders our writes after the other
  // owner's release of this tile (its reset happens after its own copy).
  std::atomic_thread_fence(std::memory_order_acquire);
  return *p;
}

void GridMap::add_span(int cy, int cx0, int cx1, int delta, int lo, int hi) {
  if (cx1 <= cx0 || delta == 0) return;
  reserve(cx0, cy, cx1 - 1, cy);
  const int ty = (cy >> kTileBits) - ty0_;
  const int row = (cy & (kTileSize - 1)) << kTileBits;
  // A cell already at the clamp the delta pushes towards does not change.
  const int sat = delta < 0 ? lo : hi;
  for (int cx = cx0; cx < cx1;) {
    const int tile_end = ((cx >> kTileBits) + 1) << kTileBits;
    const int end = std::min(cx1, tile_end);
    const int i0 = cx & (kTileSize - 1), i1 = i0 + (end - cx);
    const int tx = (cx >> kTileBits) - tx0_;
    cx = end;
    // Read first: a span that would not change leaves a shared tile shared
    // (no copy), which saves both the clone and its memory.
    if (const Tile* t = tiles_[static_cast<std::size_t>(ty) * ntx_ + tx].get()) {
      const std::int16_t* cell = t->data() + row;
      unsigned diff = 0;  // an OR of XORs, which the compiler vectorises
      for (int i = i0; i < i1; ++i) diff |= static_cast<std::uint16_t>(cell[i] ^ sat);
      if (diff == 0) continue;
    }
    std::int16_t* cell = mutable_tile(tx, ty).data() + row;
    for (int i = i0; i < i1; ++i) cell[i] = static_cast<std::int16_t>(std::clamp(cell[i] + delta, lo, hi));
  }
}

void GridMap::set(int cx, int cy, std::int16_t value) {
  if (at(cx, cy) == value) return;
  reserve(cx, cy, cx, cy);
  mutable_tile((cx >> kTileBits) - tx0_, (cy >> kTileBits) - ty0_)[((cy & (kTileSize - 1)) << kTileBits) |
                                                                    (cx & (kTileSize - 1))] = value;
}

bool GridMap::bounds(int& cx0, int& cy0, int& cx1, int& cy1) const {
  int ax = ntx_, ay = nty_, bx = -1, by = -1;
  for (int y = 0; y < nty_; ++y)
    for (int x = 0; x < ntx_; ++x)
      if (tiles_[static_cast<std::size_t>(y) * ntx_ + x]) {
        ax = std::min(ax, x);
        ay = std::min(ay, y);
        bx = std::max(bx, x);
        by = std::max(by, y);
      }
  if (bx < 0) return false;
  cx0 = (ax + tx0_) * kTileSize;
  cy0 = (ay + ty0_) * kTileSize;
  cx1 = (bx + tx0_ + 1) * kTileSize;
  cy1 = (by + ty0_ + 1) * kTileSize;
  return true;
}

std::size_t GridMap::allocated_tiles() const {
  return static_cast<std::size_t>(std::count_if(tiles_.begin(), tiles_.end(), [](const auto& p) { return !!p; }));
}

std::size_t GridMap::unique_tiles() const {
  return static_cast<std::size_t>(
      std::count_if(tiles_.begin(), tiles_.end(), [](const auto& p) { return p && p.use_count() == 1; }));
}

void GridMap::collect_tiles(std::vector<const Tile*>& out) const {
  for (const auto& p : tiles_)
    if (p) out.push_back(p.get());
}

mrpt::maps::COccupancyGridMap2D GridMap::to_mrpt() const {
  mrpt::maps::COccupancyGridMap2D m;
  int cx0 = 0, cy0 = 0, cx1 = 1, cy1 = 1;
  bounds(cx0, cy0, cx1, cy1);
  const float r = static_cast<float>(resolution_);
  m.setSize(static_cast<float>(cx0 * resolution_), static_cast<float>(cx1 * resolution_),
            static_cast<float>(cy0 * resolution_), static_cast<float>(cy1 * resolution_), r, 0.5f);
  // MRPT may round the size; map our cells through its own index functions.
  for (unsigned y = 0; y < m.getSizeY(); ++y) {
    const int cy = cell_of(m.idx2y(y));
    for (unsigned x = 0; x < m.getSizeX(); ++x) {
      const int v = at(cell_of(m.idx2x(x)), cy);
      if (v == 0) continue;
      const double p_occ = 1.0 / (1.0 + std::exp(-v / kScale));
      m.setCell(static_cast<int>(x), static_cast<int>(y), static_cast<float>(1.0 - p_occ));
    }
  }
  return m;
}

}  // namespace slam::rbpf_slam
