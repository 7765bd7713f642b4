// ROS 2 bags in rosbag2's sqlite3 storage: metadata.yaml lists the .db3
// files; each holds `topics` (id, name, type, serialization_format, ...) and
// `messages` (id, topic_id, timestamp, data = CDR). Read with SQLite, decoded
// with Fast-CDR (ros_messages.cpp).
#include <mrpt/containers/yaml.h>
#include <sqlite3.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "bag_backends.hpp"
#include "slam/io/atomic_file.hpp"
#include "slam/io/error.hpp"

namespace slam::io::detail {
namespace {

namespace fs = std::filesystem;

struct DbCloser {
  void operator()(sqlite3* db) const { sqlite3_close(db); }
};
struct StmtCloser {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};
using Db = std::unique_ptr<sqlite3, DbCloser>;
using Stmt = std::unique_ptr<sqlite3_stmt, StmtCloser>;

std::string text_column(sqlite3_stmt* s, int i) {
  const auto* p = sqlite3_column_text(s, i);
  return p ? reinterpret_cast<const char*>(p) : "";
}

// One .db3 file, opened read-only.
class Db3 {
 public:
  explicit Db3(std::string path) : path_(std::move(path)) {
    std::error_code ec;
    if (!fs::exists(path_, ec)) fail(path_, "file not found");
    if (fs::file_size(path_, ec) == 0) fail(path_, "empty file (0 bytes): a recorder that stopped before writing?");
    sqlite3* db = nullptr;
    const int rc = sqlite3_open_v2(path_.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
    db_.reset(db);
    if (rc != SQLITE_OK) fail(path_, std::string("cannot open as SQLite: ") + sqlite3_errstr(rc));
    // The topics table tells a rosbag2 file from any other SQLite file (or non-SQLite data).
    Stmt s = prepare("SELECT id, name, type, serialization_format FROM topics ORDER BY id");
    int step;
    while ((step = sqlite3_step(s.get())) == SQLITE_ROW)
      topics_.push_back({sqlite3_column_int64(s.get(), 0), text_column(s.get(), 1), text_column(s.get(), 2),
                         text_column(s.get(), 3), 0});
    check(step, "reading its topics");
    Stmt c = prepare("SELECT topic_id, COUNT(*) FROM messages GROUP BY topic_id");
    while ((step = sqlite3_step(c.get())) == SQLITE_ROW) {
      const auto id = sqlite3_column_int64(c.get(), 0);
      for (auto& t : topics_)
        if (t.id == id) t.count = static_cast<std::uint64_t>(sqlite3_column_int64(c.get(), 1));
    }
    check(step, "counting its messages");
  }

  struct Topic {
    std::int64_t id;
    std::string name, type, serialization;
    std::uint64_t count;
  };
  const std::vector<Topic>& topics() const { return topics_; }
  const std::string& path() const { return path_; }

  Stmt prepare(const std::string& sql) const {
    sqlite3_stmt* s = nullptr;
    const int rc = sqlite3_prepare_v2(db_.get(), sql.c_str(), -1, &s, nullptr);
    Stmt out(s);
    if (rc != SQLITE_OK) {
      const std::string msg = sqlite3_errmsg(db_.get());
      if (rc == SQLITE_NOTADB) fail(path_, "not an SQLite database, so not a rosbag2 .db3 file");
      if (rc == SQLITE_CORRUPT) fail(path_, "truncated or corrupt .db3 (sqlite: " + msg + ")");
      if (msg.find("no such table") != std::string::npos || msg.find("no such column") != std::string::npos)
        fail(path_, "an SQLite file but not a rosbag2 bag (" + msg + ")");
      fail(path_, "cannot read (sqlite: " + msg + ")");
    }
    return out;
  }

  void check(int step, const std::string& doing) const {
    if (step == SQLITE_DONE) return;
    const std::string msg = sqlite3_errmsg(db_.get());
    if (step == SQLITE_CORRUPT || step == SQLITE_NOTADB)
      fail(path_, "truncated or corrupt .db3 while " + doing + " (sqlite: " + msg + ")");
    fail(path_, "read error while " + doing + " (sqlite: " + msg + ")");
  }

 private:
  std::string path_;
  Db db_;
  std::vector<Topic> topics_;
};

std::string yaml_text(const mrpt::containers::yaml& node, const std::string& key) {
  if (!node.isMap() || !node.has(key) || node[key].isNullNode()) return "";
  try {
    return node[key].as<std::string>();
  } catch (const std::exception&) {
    return "";
  }
}

class Ros2Reader : public BagReader {
 public:
  explicit Ros2Reader(const std::string& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) fail(path, "not found");
    std::vector<std::string> files;
    if (fs::is_directory(path, ec)) {
      const fs::path meta = fs::path(path) / "metadata.yaml";
      if (fs::exists(meta, ec)) {
        files = from_metadata(meta.string());
      } else {
        for (const auto& e : fs::directory_iterator(path, ec))
          if (e.path().extension() == ".db3") files.push_back(e.path().string());
        if (files.empty()) fail(path, "a folder with neither metadata.yaml nor .db3 files: not a rosbag2 bag");
        std::sort(files.begin(), files.end(), split_order);
        warnings_.push_back(path + ": no metadata.yaml (the recorder did not finish?); reading its " +
                            std::to_string(files.size()) + " .db3 file(s) in name order");
      }
      path_ = path;
    } else if (fs::path(path).extension() == ".yaml") {
      files = from_metadata(path);
      path_ = path;
    } else {
      files.push_back(path);
      path_ = path;
    }
    for (const auto& f : files) dbs_.push_back(std::make_unique<Db3>(f));
    // Topics by name across split files (ids are per file).
    for (const auto& db : dbs_)
      for (const auto& t : db->topics()) {
        auto it = std::find_if(topics_.begin(), topics_.end(), [&](const BagTopic& b) { return b.name == t.name; });
        if (it == topics_.end()) {
          topics_.push_back({t.name, t.type, t.count});
          serialization_[t.name] = t.serialization;
        } else {
          it->messages += t.count;
        }
      }
  }

  std::string kind() const override {
    return "ROS 2 bag (sqlite3, " + std::to_string(dbs_.size()) + (dbs_.size() == 1 ? " file)" : " files)");
  }
  const std::string& path() const override { return path_; }
  const std::vector<BagTopic>& topics() const override { return topics_; }
  const std::vector<std::string>& warnings() const override { return warnings_; }

  void read(const std::vector<std::string>& names, const std::function<void(const BagMessage&)>& sink) override {
    for (const auto& n : names) {
      const auto it = serialization_.find(n);
      if (it != serialization_.end() && it->second != "cdr")
        fail(path_, "topic " + n + " is serialized as '" + it->second + "'; this reader decodes only 'cdr'");
    }
    for (const auto& db : dbs_) {
      std::map<std::int64_t, std::pair<const BagTopic*, ros::MessageType>> wanted;
      std::string ids;
      for (const auto& t : db->topics())
        if (std::find(names.begin(), names.end(), t.name) != names.end()) {
          const auto bt = std::find_if(topics_.begin(), topics_.end(), [&](const BagTopic& b) { return b.name == t.name; });
          wanted[t.id] = {&*bt, ros::message_type(t.type)};
          ids += (ids.empty() ? "" : ",") + std::to_string(t.id);
        }
      if (wanted.empty()) continue;
      Stmt s = db->prepare("SELECT topic_id, timestamp, data FROM messages WHERE topic_id IN (" + ids +
                           ") ORDER BY timestamp, id");
      std::map<std::int64_t, std::uint64_t> count;
      BagMessage out;
      int step;
      while ((step = sqlite3_step(s.get())) == SQLITE_ROW) {
        const auto id = sqlite3_column_int64(s.get(), 0);
        const auto& [topic, type] = wanted.at(id);
        const std::uint64_t k = ++count[id];
        const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(s.get(), 2));
        const auto size = static_cast<std::size_t>(sqlite3_column_bytes(s.get(), 2));
        out.topic = topic;
        out.receive_ns = sqlite3_column_int64(s.get(), 1);
        out.message = ros::from_cdr(type, data, size,
                                    db->path() + ": topic " + topic->name + " message " + std::to_string(k) + " (" +
                                        topic->type + ")");
        sink(out);
      }
      db->check(step, "reading its messages");
    }
  }

 private:
  // bag_0.db3, bag_1.db3, ..., bag_10.db3: by the number before the extension.
  static bool split_order(const std::string& a, const std::string& b) {
    auto number = [](const std::string& p) {
      const std::string stem = fs::path(p).stem().string();
      const auto u = stem.find_last_of('_');
      try {
        return u == std::string::npos ? 0L : std::stol(stem.substr(u + 1));
      } catch (const std::exception&) {
        return 0L;
      }
    };
    return number(a) != number(b) ? number(a) < number(b) : a < b;
  }

  std::vector<std::string> from_metadata(const std::string& meta) {
    std::ifstream in(meta);
    if (!in) fail(meta, "cannot read");
    std::stringstream text;
    text << in.rdbuf();
    mrpt::containers::yaml y;
    try {
      y = mrpt::containers::yaml::FromText(text.str());
    } catch (const std::exception& e) {
      // MRPT's message carries a call stack: keep its "Message:" line.
      std::string what = e.what();
      const auto m = what.find("Message:");
      if (m != std::string::npos) what = what.substr(m + 8, what.find('\n', m) - m - 8);
      fail(meta, "not valid YAML:" + what);
    }
    if (!y.isMap() || !y.has("rosbag2_bagfile_information") || !y["rosbag2_bagfile_information"].isMap())
      fail(meta, "no 'rosbag2_bagfile_information' map: not a rosbag2 metadata.yaml");
    const auto& info = y["rosbag2_bagfile_information"];
    const std::string storage = yaml_text(info, "storage_identifier");
    if (storage == "mcap")
      fail(meta, std::string("MCAP storage: ") + mcap_hint());
    if (!storage.empty() && storage != "sqlite3")
      fail(meta, "storage '" + storage + "' is not supported (only sqlite3)");
    const std::string compression = yaml_text(info, "compression_format");
    if (!compression.empty())
      fail(meta, "compressed bag (" + compression + ", mode " + yaml_text(info, "compression_mode") +
                     "): decompress it first (`ros2 bag decompress` or `ros2 bag convert`)");
    if (!info.has("relative_file_paths") || !info["relative_file_paths"].isSequence() ||
        info["relative_file_paths"].asSequence().empty())
      fail(meta, "lists no files (relative_file_paths)");
    const fs::path dir = fs::path(meta).parent_path();
    std::vector<std::string> files;
    for (const auto& p : info["relative_file_paths"].asSequence()) {
      std::string rel;
      try {
        rel = p.as<std::string>();
      } catch (const std::exception&) {
        fail(meta, "relative_file_paths holds a non-text entry");
      }
      // Early rosbag2 versions wrote the paths with the bag folder in front.
      std::error_code ec;
      fs::path f = dir / rel;
      if (!fs::exists(f, ec) && fs::exists(dir / fs::path(rel).filename(), ec)) f = dir / fs::path(rel).filename();
      if (!fs::exists(f, ec))
        fail(meta, "lists " + rel + ", which is missing (" + f.string() + "): copy the whole bag folder");
      files.push_back(f.string());
    }
    return files;
  }

  std::string path_;
  std::vector<std::unique_ptr<Db3>> dbs_;
  std::vector<BagTopic> topics_;
  std::map<std::string, std::string> serialization_;
  std::vector<std::string> warnings_;
};

// --- writer ----------------------------------------------------------------------

class Ros2Writer : public BagWriter {
 public:
  explicit Ros2Writer(std::string folder) : folder_(std::move(folder)) {
    while (folder_.size() > 1 && folder_.back() == '/') folder_.pop_back();
    std::error_code ec;
    if (fs::exists(folder_, ec)) fail(folder_, "already exists; rosbag2 bags are new folders");
    tmp_ = folder_ + ".partial";
    fs::remove_all(tmp_, ec);
    fs::create_directories(tmp_, ec);
    if (ec) fail(folder_, "cannot create " + tmp_ + ": " + ec.message());
    file_ = fs::path(folder_).filename().string() + "_0.db3";
    sqlite3* db = nullptr;
    if (sqlite3_open_v2((fs::path(tmp_) / file_).c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
        SQLITE_OK) {
      db_.reset(db);
      fail(folder_, std::string("cannot create the .db3: ") + sqlite3_errmsg(db));
    }
    db_.reset(db);
    // rosbag2's schema version 2 (offered_qos_profiles, no schema table): every
    // rosbag2 release from Foxy on reads it.
    exec("PRAGMA journal_mode=MEMORY; PRAGMA synchronous=OFF;"
         "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,"
         " serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);"
         "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp INTEGER NOT NULL,"
         " data BLOB NOT NULL);"
         "CREATE INDEX timestamp_idx ON messages (timestamp ASC);"
         "BEGIN TRANSACTION;");
    sqlite3_stmt* s = nullptr;
    sqlite3_prepare_v2(db_.get(), "INSERT INTO messages (timestamp, topic_id, data) VALUES (?, ?, ?)", -1, &s, nullptr);
    insert_.reset(s);
  }

  ~Ros2Writer() override {
    if (!closed_) {
      insert_.reset();
      db_.reset();
      std::error_code ec;
      fs::remove_all(tmp_, ec);
    }
  }

  void write(const std::string& topic, std::int64_t receive_ns, const ros::Message& message) override {
    auto it = std::find_if(topics_.begin(), topics_.end(), [&](const Topic& t) { return t.name == topic; });
    if (it == topics_.end()) {
      Topic t{static_cast<std::int64_t>(topics_.size() + 1), topic, ros::ros2_type_name(ros::message_type(message)), 0};
      sqlite3_stmt* s = nullptr;
      sqlite3_prepare_v2(db_.get(),
                         "INSERT INTO topics (id, name, type, serialization_format, offered_qos_profiles) "
                         "VALUES (?, ?, ?, 'cdr', '')",
                         -1, &s, nullptr);
      Stmt st(s);
      sqlite3_bind_int64(s, 1, t.id);
      sqlite3_bind_text(s, 2, t.name.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_text(s, 3, t.type.c_str(), -1, SQLITE_TRANSIENT);
      step(s, "adding topic " + topic);
      topics_.push_back(t);
      it = topics_.end() - 1;
    } else if (it->type != ros::ros2_type_name(ros::message_type(message))) {
      fail(folder_, "topic " + topic + " is " + it->type + "; cannot write a " +
                        ros::ros2_type_name(ros::message_type(message)) + " to it");
    }
    const auto blob = ros::to_cdr(message);
    sqlite3_bind_int64(insert_.get(), 1, receive_ns);
    sqlite3_bind_int64(insert_.get(), 2, it->id);
    sqlite3_bind_blob(insert_.get(), 3, blob.data(), static_cast<int>(blob.size()), SQLITE_TRANSIENT);
    step(insert_.get(), "writing a message");
    sqlite3_reset(insert_.get());
    ++it->count;
    first_ns_ = std::min(first_ns_, receive_ns);
    last_ns_ = std::max(last_ns_, receive_ns);
  }

  void close() override {
    exec("COMMIT;");
    insert_.reset();
    db_.reset();
    std::uint64_t total = 0;
    for (const auto& t : topics_) total += t.count;
    const std::int64_t start = total ? first_ns_ : 0, duration = total ? last_ns_ - first_ns_ : 0;
    std::ostringstream y;
    y << "rosbag2_bagfile_information:\n"
      << "  version: 5\n"
      << "  storage_identifier: sqlite3\n"
      << "  duration:\n    nanoseconds: " << duration << "\n"
      << "  starting_time:\n    nanoseconds_since_epoch: " << start << "\n"
      << "  message_count: " << total << "\n"
      << "  topics_with_message_count:" << (topics_.empty() ? " []\n" : "\n");
    for (const auto& t : topics_)
      y << "    - topic_metadata:\n"
        << "        name: " << t.name << "\n"
        << "        type: " << t.type << "\n"
        << "        serialization_format: cdr\n"
        << "        offered_qos_profiles: \"\"\n"
        << "      message_count: " << t.count << "\n";
    y << "  compression_format: \"\"\n"
      << "  compression_mode: \"\"\n"
      << "  relative_file_paths:\n    - " << file_ << "\n"
      << "  files:\n    - path: " << file_ << "\n"
      << "      starting_time:\n        nanoseconds_since_epoch: " << start << "\n"
      << "      duration:\n        nanoseconds: " << duration << "\n"
      << "      message_count: " << total << "\n";
    write_text_file((fs::path(tmp_) / "metadata.yaml").string(), y.str());
    fs::rename(tmp_, folder_);
    closed_ = true;
  }

 private:
  struct Topic {
    std::int64_t id;
    std::string name, type;
    std::uint64_t count;
  };

  void exec(const char* sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_.get(), sql, nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string msg = err ? err : "?";
      sqlite3_free(err);
      fail(folder_, "SQLite: " + msg);
    }
  }
  void step(sqlite3_stmt* s, const std::string& doing) {
    if (sqlite3_step(s) != SQLITE_DONE) fail(folder_, doing + ": SQLite: " + sqlite3_errmsg(db_.get()));
  }

  std::string folder_, tmp_, file_;
  Db db_;
  Stmt insert_;
  std::vector<Topic> topics_;
  std::int64_t first_ns_ = INT64_MAX, last_ns_ = INT64_MIN;
  bool closed_ = false;
};

}  // namespace

std::unique_ptr<BagReader> open_ros2_bag(const std::string& path) { return std::make_unique<Ros2Reader>(path); }
std::unique_ptr<BagWriter> create_ros2_bag(const std::string& folder) { return std::make_unique<Ros2Writer>(folder); }

}  // namespace slam::io::detail
