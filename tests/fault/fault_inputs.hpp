#pragma once
#include <functional>
#include <map>
#include <string>

#include "slam/io/npy.hpp"

namespace slam::fault {

/// The simulator's data set of tests/fault/fault_world.ini (ECE276A layout:
/// Encoders20.npz, Hokuyo20.npz, Imu20.npz, Kinect20.npz, dataRGBD/), made
/// once per build by build/tools/slam_sim and kept under the build folder.
const std::string& base_set();

/// A fresh copy of the base set in `dir` (created), for one case to break.
std::string copy_set(const std::string& dir);

/// Rewrites `path` (an .npz) after `edit` changed its arrays.
void edit_npz(const std::string& path, const std::function<void(std::map<std::string, io::NpyArray>&)>& edit);

/// An ini for slam_app on an ECE276A folder, with the simulated robot's lidar
/// mount and a small filter (the cases test failures, not accuracy); `extra`
/// is appended (more sections or keys).
std::string write_ece276a_ini(const std::string& ini_path, const std::string& data_dir, bool camera,
                              const std::string& extra = "");

/// The set as a CARMEN log (FLASER lines with the dead-reckoning pose at each
/// scan, ODOM lines at the encoder stamps). `equal_scan_stamps`: every FLASER
/// line gets the first scan's stamp (a recorder whose clock stood still).
void write_carmen_log(const std::string& set_dir, const std::string& path, bool equal_scan_stamps = false);

/// The set as a plain (uncompressed) MRPT action-observation rawlog.
void write_rawlog_of(const std::string& set_dir, const std::string& path);

/// The raw bytes of a file, and back.
std::string read_bytes(const std::string& path);
void write_bytes(const std::string& path, const std::string& bytes);

}  // namespace slam::fault
