#pragma once
#include <mrpt/maps/COccupancyGridMap2D.h>

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace slam::rbpf_slam {

/// floor() / ceil() to int without a libm call (exact for |v| < 2^31).
inline int floor_int(double v) {
  const int i = static_cast<int>(v);
  return i - (v < i);
}
inline int ceil_int(double v) { return -floor_int(-v); }

/// Log-odds occupancy grid made of fixed-size tiles held by shared pointers
/// with copy-on-write: copying a map copies only its tile-pointer table, and
/// a write clones just the tiles it touches that another map still shares.
/// That is what makes one map per particle affordable. The grid grows as
/// cells are written; unwritten cells read as unknown (0).
/// Cells store log-odds * kScale as int16.
class GridMap {
 public:
  static constexpr int kTileBits = 5;
  static constexpr int kTileSize = 1 << kTileBits;  ///< cells per tile side
  static constexpr double kScale = 100.0;           ///< int16 units per log-odds unit
  using Tile = std::array<std::int16_t, kTileSize * kTileSize>;
  /// Tile-table size beyond which reserve() throws std::length_error (4 M
  /// tiles: 3.3 km square at 5 cm, a 64 MB table per map).
  static constexpr double kMaxTiles = 4.0 * 1024 * 1024;

  explicit GridMap(double resolution = 0.05);

  double resolution() const { return resolution_; }
  int cell_of(double metres) const { return floor_int(metres / resolution_); }

  /// Log-odds * kScale of a cell; 0 outside the allocated area.
  std::int16_t at(int cx, int cy) const {
    const int tx = (cx >> kTileBits) - tx0_, ty = (cy >> kTileBits) - ty0_;
    if (tx < 0 || ty < 0 || tx >= ntx_ || ty >= nty_) return 0;
    const Tile* t = tiles_[static_cast<std::size_t>(ty) * ntx_ + tx].get();
    return t ? (*t)[((cy & (kTileSize - 1)) << kTileBits) | (cx & (kTileSize - 1))] : 0;
  }
  /// The tile holding a cell (nullptr if unknown), for fast window reads.
  const Tile* tile(int tx, int ty) const {
    tx -= tx0_;
    ty -= ty0_;
    if (tx < 0 || ty < 0 || tx >= ntx_ || ty >= nty_) return nullptr;
    return tiles_[static_cast<std::size_t>(ty) * ntx_ + tx].get();
  }

  /// Makes room for cells [cx0, cx1] x [cy0, cy1] (grows the table; tiles stay
  /// unallocated). Throws std::length_error beyond kMaxTiles.
  void reserve(int cx0, int cy0, int cx1, int cy1);
  /// Adds delta to cells cx0..cx1-1 of row cy, clamped to [lo, hi].
  void add_span(int cy, int cx0, int cx1, int delta, int lo, int hi);
  void add(int cx, int cy, int delta, int lo, int hi) { add_span(cy, cx, cx + 1, delta, lo, hi); }
  /// Sets one cell (a shared tile is copied only if the value changes).
  void set(int cx, int cy, std::int16_t value);

  /// Cell bounds of the allocated tiles (inclusive-exclusive); empty if none.
  bool bounds(int& cx0, int& cy0, int& cx1, int& cy1) const;
  std::size_t allocated_tiles() const;
  /// Tiles this map shares with no other map (cloned on its own writes).
  std::size_t unique_tiles() const;
  /// Appends the address of every allocated tile (to count distinct tiles over many maps).
  void collect_tiles(std::vector<const Tile*>& out) const;
  /// Bytes of this map's tile-pointer table.
  std::size_t table_bytes() const { return tiles_.capacity() * sizeof(tiles_[0]); }

  /// MRPT export over the allocated area (cell value = probability of free, MRPT's convention).
  mrpt::maps::COccupancyGridMap2D to_mrpt() const;

 private:
  Tile& mutable_tile(int tx, int ty);  // table coordinates already offset
  double resolution_;
  int tx0_ = 0, ty0_ = 0, ntx_ = 0, nty_ = 0;
  std::vector<std::shared_ptr<Tile>> tiles_;
};

}  // namespace slam::rbpf_slam
