#pragma once
// Planar trajectories and the relations files of Kuemmerle et al. 2009:
// reading, writing, and drawing relations from a dense trajectory.
#include <mrpt/poses/CPose2D.h>

#include <cstddef>
#include <istream>
#include <string>
#include <vector>

#include "slam/io/tum.hpp"

namespace slam::eval {

struct StampedPose2D {
  double t = 0;
  mrpt::poses::CPose2D pose;
};
using Trajectory2D = std::vector<StampedPose2D>;

/// Projects a TUM trajectory onto the plane: (x, y, yaw) of each pose.
Trajectory2D to_planar(const std::vector<slam::io::TumPose>& poses);
/// read_tum + to_planar.
Trajectory2D read_planar_tum(const std::string& path);
/// The trajectory of a frame mounted at `mount` on the body (each pose (+)
/// mount): for references given in a sensor's frame, e.g. the laser's.
Trajectory2D in_frame(const Trajectory2D& body, const mrpt::poses::CPose2D& mount);

/// One line of a relations file: the reference relative pose from the robot
/// pose at t1 to the robot pose at t2 (expressed in the frame of the pose at t1).
struct Relation {
  double t1 = 0, t2 = 0;
  mrpt::poses::CPose2D delta;  ///< x, y, yaw; z/roll/pitch of the file are ignored
  std::size_t line = 0;        ///< 1-based line in the file
};

/// Parses `timestamp1 timestamp2 x y z roll pitch yaw` lines ('#' and blank
/// lines skipped). Throws slam::io::InputError "<name>: line N: ..." on a
/// malformed line (wrong field count, non-number, non-finite value).
std::vector<Relation> parse_relations(std::istream& in, const std::string& name);
/// Opens `path` (InputError naming it if unreadable) and parses it.
std::vector<Relation> read_relations(const std::string& path);

/// Relations drawn from a dense ground-truth (or reference) trajectory, so
/// the relation metric applies to data that has no hand-made relations file.
struct RelationOptions {
  /// Short-term: a relation starts every `short_spacing_m` of travel and ends
  /// at the first pose `short_distance_m` further along the path, if that
  /// pose is reached within `short_max_s` (Kuemmerle's relations are mostly
  /// such pairs of nearby scans).
  double short_spacing_m = 1.0, short_distance_m = 1.0, short_max_s = 60.0;
  /// Revisits: from a pose every `revisit_spacing_m` of travel, to each later
  /// visit of the same place: poses at least `revisit_min_gap_s` later and
  /// within `revisit_radius_m`; per visit (a run of consecutive such poses)
  /// the nearest one. These measure global consistency (loop closure).
  double revisit_spacing_m = 2.0, revisit_min_gap_s = 120.0, revisit_radius_m = 1.0;
  /// At most this many revisit relations per start pose (nearest visits first).
  int revisit_max_per_start = 4;
};
struct GeneratedRelations {
  std::vector<Relation> short_term, revisits;
};
/// Both kinds of relation from `truth` (sorted by stamp first). Deterministic.
GeneratedRelations make_relations(const Trajectory2D& truth, const RelationOptions& options = {});
/// Writes relations in the relations-file format (stamps to the microsecond), atomically.
void write_relations(const std::string& path, const std::vector<Relation>& relations, const std::string& comment);

}  // namespace slam::eval
