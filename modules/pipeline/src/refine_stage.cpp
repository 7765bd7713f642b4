#include "refine_stage.hpp"

#include <stdexcept>

#include "map_outputs.hpp"
#include "slam/pose_graph/refine.hpp"
#include "slam/rbpf_slam/map_update.hpp"

namespace slam::pipeline {
namespace {

Json refine_summary(const pose_graph::RefineStats& st) {
  return {{"keyframes", st.keyframes},
          {"sequential_edges", st.sequential_edges},
          {"odometry_edges", st.odometry_edges},
          {"submaps", st.submaps},
          {"loop_closures_tested", st.loop_closures_tested},
          {"loop_closures_accepted", st.loop_closures_accepted},
          {"loop_closures_rejected", st.loop_closures_rejected},
          {"loop_closures_active", st.closures.size()},
          {"loop_wide_searches", st.loop_wide_searches},
          {"loop_wide_matches", st.loop_wide_matches},
          {"optimizations", st.optimizations},
          {"seconds", st.seconds},
          {"sequential_s", st.seconds_sequential},
          {"loops_s", st.seconds_loops},
          {"optimize_s", st.seconds_optimize},
          {"non_keyframes_s", st.seconds_non_keyframes}};
}

std::vector<mrpt::poses::CPose2D> poses_of(const std::vector<odometry::TimedPose>& path) {
  std::vector<mrpt::poses::CPose2D> out;
  out.reserve(path.size());
  for (const auto& p : path) out.push_back(p.pose);
  return out;
}

}  // namespace

RefineStageResult run_refine_stage(const RefineStageOptions& o, const io::SensorLog& log,
                                   const std::vector<odometry::TimedPose>& estimate,
                                   const std::vector<odometry::TimedPose>& odometry) {
  if (estimate.size() != log.scans.size() || odometry.size() != log.scans.size())
    throw std::logic_error("refine: the estimate and the odometry must hold one pose per scan");
  std::vector<double> stamps;
  for (const auto& p : odometry) stamps.push_back(p.t);
  const std::vector<mrpt::obs::CObservation2DRangeScan::ConstPtr> scans(log.scans.begin(), log.scans.end());
  pose_graph::RefineStats st;
  const auto refined = pose_graph::refine_trajectory(poses_of(estimate), scans, o.graph, &st, poses_of(odometry), stamps);
  RefineStageResult r;
  r.trajectory.reserve(refined.size());
  for (std::size_t i = 0; i < refined.size(); ++i) r.trajectory.push_back({estimate[i].t, refined[i]});
  r.seconds = st.seconds;
  r.summary = refine_summary(st);
  r.closures = std::move(st.closures);
  return r;
}

io::GeoRef rebuild_map(const rbpf_slam::RbpfOptions& mapping, const io::SensorLog& log,
                       const std::vector<odometry::TimedPose>& trajectory,
                       const std::vector<odometry::TimedPose>& odometry, const RunContext& run,
                       const rbpf_slam::GridMap* base_map, std::vector<std::uint8_t>* cells) {
  const auto map = rbpf_slam::map_from_trajectory(log.scans, poses_of(trajectory), mapping.map, mapping.match,
                                             mapping.update_distance, mapping.update_angle, base_map);
  return write_map_outputs(run.dir, map, odometry, trajectory, cells);
}

}  // namespace slam::pipeline
