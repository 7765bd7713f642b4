#pragma once
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose2D.h>

#include <cstddef>
#include <vector>

namespace slam::pose_graph {

/// How map consistency is scored (see score_consistency).
struct ConsistencyOptions {
  double resolution = 0.05;  ///< m per cell of the evidence grid
  double min_range = 0.10;   ///< m; shorter beams are ignored
  double max_range = 30.0;   ///< m; longer beams (and "no return" codes) are ignored
  int scan_stride = 1;       ///< score every n-th scan used (all used scans build the grid)
  /// Scans closer than this much travel and turn to the last scan used are
  /// skipped altogether (a robot standing still adds nothing but time).
  double min_travel = 0.0;   ///< m
  double min_turn = 0.0;     ///< rad
  /// A cell is free when the rays that cross it outweigh the beams that end
  /// in it: passes * miss_weight > hits * hit_weight + free_margin (log-odds
  /// of an occupancy grid: hit +0.85, miss -0.4, free below p = 0.2). A beam
  /// ends in free space when its cell and the 8 around it are free.
  double hit_weight = 0.85, miss_weight = 0.4, free_margin = 1.4;
  std::size_t worst_scans = 5;  ///< how many of the least consistent scans to list
  /// The same share within stretches of this much travel (each stretch its
  /// own map): what the scans contradict locally (moving people, glass,
  /// noise). The excess over it is what distant parts of the trajectory
  /// contradict: a misplaced revisit. 0 = no local scoring.
  double local_travel = 20.0;
};

struct ScanConsistency {
  std::size_t scan = 0;    ///< index into the scans
  double free_share = 0;   ///< share of its beams that end in free space of the map
};

/// Does the map built from every scan at its pose contradict the scans?
/// A beam that ends in a cell other rays cross again and again (a wall seen
/// where the map says free space) means two visits disagree: a misplaced
/// revisit puts walls where the other visit looked through.
struct ConsistencyReport {
  std::size_t beams = 0;          ///< scored beam end points
  double free_share = 0;          ///< share of them ending in free space of the map
  double agreement = 0;           ///< share ending in (or next to) an occupied cell
  double local_free_share = 0;    ///< the share against maps of local_travel stretches alone
  /// free_share - local_free_share: contradictions between distant parts
  /// of the trajectory, the sign of a map that does not close.
  double excess() const { return free_share - local_free_share; }
  std::vector<ScanConsistency> worst;  ///< least consistent scans, worst first
  std::size_t scans_used = 0;     ///< scans that built and scored the map (min_travel, min_turn)
};

/// Scores scans[i] at poses[i] (robot body poses; the scan's sensorPose is
/// the mount). Null scans are skipped. Deterministic. Throws
/// std::invalid_argument when the sizes differ.
ConsistencyReport score_consistency(const std::vector<mrpt::obs::CObservation2DRangeScan::ConstPtr>& scans,
                                    const std::vector<mrpt::poses::CPose2D>& poses,
                                    const ConsistencyOptions& options = {});

}  // namespace slam::pose_graph
