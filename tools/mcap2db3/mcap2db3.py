#!/usr/bin/env python3
"""Rewrites a ROS 2 MCAP bag (the rosbag2 default since Iron) as a rosbag2 sqlite3
bag that slam_app reads, with Foxglove's maintained MCAP reader (PyPI `mcap`;
`tools/setup.sh --with-mcap` installs it). The CDR messages are copied byte for
byte with their log (receive) times; nothing is decoded here.

  tools/mcap2db3/mcap2db3.py IN.mcap OUT_DIR [--topics /scan,/odom,...]

IN may also be a rosbag2 folder whose metadata.yaml names MCAP storage (its .mcap
files are read in order). OUT_DIR must not exist; it is written under a temporary
name and renamed when complete. Channels whose encoding is not CDR are skipped.
"""
import argparse, glob, os, shutil, sqlite3, sys

try:
    from mcap.reader import make_reader
    from mcap.exceptions import McapError
except ImportError:
    sys.exit("mcap2db3: the Python package 'mcap' is missing: run tools/setup.sh --with-mcap")


def inputs(path):
    if os.path.isdir(path):
        files = sorted(glob.glob(os.path.join(path, "*.mcap")))
        if not files:
            sys.exit(f"mcap2db3: {path}: a folder without .mcap files")
        return files
    if not os.path.exists(path):
        sys.exit(f"mcap2db3: {path}: not found")
    return [path]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("input")
    ap.add_argument("output")
    ap.add_argument("--topics", default="", help="comma list; default all CDR topics")
    a = ap.parse_args()
    out = a.output.rstrip("/")
    if os.path.exists(out):
        sys.exit(f"mcap2db3: {out}: already exists; rosbag2 bags are new folders")
    wanted = set(t for t in a.topics.split(",") if t)
    tmp = out + ".partial"
    shutil.rmtree(tmp, ignore_errors=True)
    os.makedirs(tmp)
    name = os.path.basename(out) + "_0.db3"
    db = sqlite3.connect(os.path.join(tmp, name))
    # rosbag2's schema version 2, as slam::io::BagWriter writes it.
    db.executescript(
        "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,"
        " serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);"
        "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp INTEGER NOT NULL,"
        " data BLOB NOT NULL);"
        "CREATE INDEX timestamp_idx ON messages (timestamp ASC);")
    topics = {}  # name -> [id, type, count]
    skipped = set()
    first, last = None, None
    try:
        for path in inputs(a.input):
            with open(path, "rb") as f:
                try:
                    for schema, channel, message in make_reader(f).iter_messages(log_time_order=True):
                        if wanted and channel.topic not in wanted:
                            continue
                        if channel.message_encoding != "cdr" or schema is None:
                            skipped.add(f"{channel.topic} ({channel.message_encoding})")
                            continue
                        t = topics.get(channel.topic)
                        if t is None:
                            t = topics[channel.topic] = [len(topics) + 1, schema.name, 0]
                            db.execute("INSERT INTO topics VALUES (?, ?, ?, 'cdr', '')",
                                       (t[0], channel.topic, schema.name))
                        db.execute("INSERT INTO messages (topic_id, timestamp, data) VALUES (?, ?, ?)",
                                   (t[0], message.log_time, message.data))
                        t[2] += 1
                        first = message.log_time if first is None else min(first, message.log_time)
                        last = message.log_time if last is None else max(last, message.log_time)
                except (McapError, EOFError, ValueError) as e:
                    raise SystemExit(f"mcap2db3: {path}: not a readable MCAP file (truncated or corrupt?"
                                     f" `mcap recover` rebuilds a cut-off recording): {e}")
        if not topics:
            raise SystemExit(f"mcap2db3: {a.input}: no CDR messages" +
                             (f" on {a.topics}" if wanted else "") + (f"; skipped {', '.join(sorted(skipped))}" if skipped else ""))
        db.commit()
        db.close()
        total = sum(t[2] for t in topics.values())
        lines = ["rosbag2_bagfile_information:", "  version: 5", "  storage_identifier: sqlite3",
                 f"  duration:\n    nanoseconds: {last - first}",
                 f"  starting_time:\n    nanoseconds_since_epoch: {first}", f"  message_count: {total}",
                 "  topics_with_message_count:"]
        for topic, (_, typ, n) in topics.items():
            lines += [f"    - topic_metadata:\n        name: {topic}\n        type: {typ}\n"
                      f"        serialization_format: cdr\n        offered_qos_profiles: \"\"\n      message_count: {n}"]
        lines += ["  compression_format: \"\"", "  compression_mode: \"\"", f"  relative_file_paths:\n    - {name}",
                  f"  files:\n    - path: {name}\n      starting_time:\n        nanoseconds_since_epoch: {first}\n"
                  f"      duration:\n        nanoseconds: {last - first}\n      message_count: {total}"]
        with open(os.path.join(tmp, "metadata.yaml"), "w") as f:
            f.write("\n".join(lines) + "\n")
        os.rename(tmp, out)
    except BaseException:
        db.close()
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    print(f"mcap2db3: {a.input} -> {out}: " + ", ".join(f"{k} {v[2]}" for k, v in topics.items()))
    if skipped:
        print(f"mcap2db3: skipped non-CDR channels: {', '.join(sorted(skipped))}", file=sys.stderr)


if __name__ == "__main__":
    main()
