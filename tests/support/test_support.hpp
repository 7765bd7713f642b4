#pragma once
#include <string>

namespace slam::test {

/// Folder with the real recorded data (../shared/data), or "" when absent.
std::string data_dir();
/// A fresh, empty temporary folder unique to the calling test.
std::string temp_dir(const std::string& tag);
/// Makes sure python3 can import numpy, installing it with pip if needed.
/// Returns "" on success, else why not (callers GTEST_SKIP with it).
std::string ensure_numpy();
/// Runs a shell command, returns its exit status; output goes to `output` if given.
int run(const std::string& command, std::string* output = nullptr);
/// Writes text to a file (test fixtures).
void write_file(const std::string& path, const std::string& content);

}  // namespace slam::test
