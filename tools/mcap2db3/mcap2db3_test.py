#!/usr/bin/env python3
"""Test of mcap2db3.py: the ROS 2 fixture (tests/data/sim_ros2/bag) written as MCAP
with the mcap package's writer, converted back, must hold the same messages, and
slam_app must read it; a truncated MCAP must fail naming the file.
  mcap2db3_test.py SOURCE_DIR SLAM_APP   (exit 77 = skipped: no 'mcap' package)"""
import os, sqlite3, subprocess, sys, tempfile

try:
    from mcap.writer import Writer
except ImportError:
    print("SKIP: the Python package 'mcap' is missing (tools/setup.sh --with-mcap)")
    sys.exit(77)

src, app = sys.argv[1], sys.argv[2]
tool = os.path.join(src, "tools/mcap2db3/mcap2db3.py")
fixture = os.path.join(src, "tests/data/sim_ros2/bag/bag_0.db3")


def rows(db3):
    db = sqlite3.connect(db3)
    topics = {i: (n, t) for i, n, t in db.execute("SELECT id, name, type FROM topics")}
    out = [(topics[i][0], topics[i][1], ts, bytes(d)) for i, ts, d in
           db.execute("SELECT topic_id, timestamp, data FROM messages ORDER BY timestamp, id")]
    db.close()
    return out


failures = 0


def check(cond, what):
    global failures
    if not cond:
        failures += 1
        print("FAILED:", what)


with tempfile.TemporaryDirectory() as tmp:
    source = rows(fixture)
    mcap_path = os.path.join(tmp, "run.mcap")
    with open(mcap_path, "wb") as f:
        w = Writer(f)
        w.start(profile="ros2", library="mcap2db3_test")
        channels = {}
        for topic, typ, ts, data in source:
            if topic not in channels:
                sid = w.register_schema(name=typ, encoding="ros2msg", data=b"")
                channels[topic] = w.register_channel(topic=topic, message_encoding="cdr", schema_id=sid)
            w.add_message(channel_id=channels[topic], log_time=ts, data=data, publish_time=ts)
        w.finish()
    out = os.path.join(tmp, "converted")
    r = subprocess.run([sys.executable, tool, mcap_path, out], capture_output=True, text=True)
    check(r.returncode == 0, f"conversion failed: {r.stderr}")
    converted = rows(os.path.join(out, "converted_0.db3"))
    check(len(converted) == len(source), f"{len(converted)} messages, expected {len(source)}")
    check(converted == source, "messages differ from the source bag")
    r = subprocess.run([app, "--ini", os.path.join(src, "config/rosbag.ini"), "--set", f"input.path={out}",
                        "--set", "slam.enabled=false", "--out", os.path.join(tmp, "o"), "--quiet"],
                       capture_output=True, text=True)
    check(r.returncode == 0, f"slam_app failed on the converted bag: {r.stderr}")
    check(os.path.exists(os.path.join(tmp, "o/trajectory.tum")), "no trajectory")
    # A recorder that died mid-file.
    data = open(mcap_path, "rb").read()
    cut = os.path.join(tmp, "cut.mcap")
    open(cut, "wb").write(data[: len(data) // 2])
    r = subprocess.run([sys.executable, tool, cut, os.path.join(tmp, "cut_out")], capture_output=True, text=True)
    check(r.returncode != 0 and cut in r.stderr + r.stdout, f"truncated MCAP: exit {r.returncode}, {r.stderr}")
    check(not os.path.exists(os.path.join(tmp, "cut_out")), "a failed conversion left its output")

print(f"{1 if failures == 0 else 0} passed, {1 if failures else 0} failed")
sys.exit(1 if failures else 0)
