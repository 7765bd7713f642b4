#pragma once
#include <map>
#include <string>
#include <vector>

#include "slam/io/npy.hpp"

namespace slam::io {

/// All arrays of a `.npz` file, by key (the entry name without ".npy").
class NpzFile {
 public:
  /// Reads every entry; throws InputError naming the file for a missing or
  /// corrupt archive, or an entry whose declared size its compressed data
  /// cannot hold (a zip bomb). An entry that is not a readable array (a
  /// string or object array, say) is an error only when asked for.
  static NpzFile read(const std::string& path);

  const std::string& path() const { return path_; }
  bool has(const std::string& key) const { return arrays_.count(key) != 0; }
  /// The array or an InputError "<file>: missing key '<key>'" (or why the
  /// entry could not be read).
  const NpyArray& at(const std::string& key) const;
  /// Every entry's key, readable or not.
  std::vector<std::string> keys() const;

  // Checked accessors: each throws InputError naming file and key.
  /// A 1-d array (or a (1,N)/(N,1) one) of any numeric dtype as doubles.
  std::vector<double> vector(const std::string& key) const;
  /// A 0-d array (or a one-element array) as a double.
  double scalar(const std::string& key) const;
  /// A 2-d array with `rows` rows as doubles in C order; cols returned.
  std::vector<double> matrix(const std::string& key, std::size_t rows, std::size_t* cols) const;

 private:
  std::string path_;
  std::map<std::string, NpyArray> arrays_;
  std::map<std::string, std::string> unreadable_;  ///< key -> why parse_npy refused it
};

/// Writes arrays as a `.npz` that numpy.load reads. `compress` chooses
/// deflate over stored entries. Written to a temporary file then renamed.
/// Entry time stamps are fixed so the same arrays give the same bytes.
void write_npz(const std::string& path, const std::map<std::string, NpyArray>& arrays,
               bool compress);

}  // namespace slam::io
