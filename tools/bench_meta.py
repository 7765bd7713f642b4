"""What every benchmark result file records about the run that produced it:
the command, the commit, the machine and its load (other jobs share it), so a
figure in the README can always be traced to a command and a machine state.

  import bench_meta; m = bench_meta.start(sys.argv); ...; bench_meta.finish(m)
  python3 tools/bench_meta.py start|finish FILE [ARGS...]   (for shell scripts)
"""
import shlex
import datetime, json, os, platform, subprocess, sys, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _git(*args):
    try:
        return subprocess.check_output(["git", "-C", ROOT, *args], stderr=subprocess.DEVNULL, text=True).strip()
    except (OSError, subprocess.CalledProcessError):
        return None


def _cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or None


def load():
    """1, 5 and 15 minute load averages."""
    return [round(v, 2) for v in os.getloadavg()]


def start(argv):
    rel = os.path.relpath(os.path.abspath(argv[0]), ROOT) if argv else ""
    return {
        "command": shlex.join([rel] + list(argv[1:])),
        "commit": _git("rev-parse", "--short", "HEAD"),
        # Changes that can affect a result: the results files and the text around them cannot.
        "uncommitted_changes": bool(_git("status", "--porcelain", "--untracked-files=no", "--", ".",
                                         ":(exclude)docs", ":(exclude)*.md")),
        "started_utc": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "machine": {"cores": os.cpu_count(), "cpu": _cpu_model(),
                    "memory_gib": round(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30, 1)},
        "load_at_start": load(),
        "_t0": time.time(),
    }


def finish(meta):
    meta = dict(meta)
    meta["load_at_end"] = load()
    meta["wall_s"] = round(time.time() - meta.pop("_t0"), 1)
    return meta


def write(path, meta, results):
    """Writes {"meta": ..., "results": ...} atomically."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump({"meta": meta, "results": results}, f, indent=1)
        f.write("\n")
    os.replace(tmp, path)


if __name__ == "__main__":
    # Shell scripts: `start FILE CMD...` writes the start record, `finish FILE RESULTS.json OUT.json`
    # merges it with the results into the final file.
    if len(sys.argv) >= 3 and sys.argv[1] == "start":
        json.dump(start(sys.argv[3:]), open(sys.argv[2], "w"))
    elif len(sys.argv) == 5 and sys.argv[1] == "finish":
        write(sys.argv[4], finish(json.load(open(sys.argv[2]))), json.load(open(sys.argv[3])))
    else:
        sys.exit("usage: bench_meta.py start META.json CMD... | finish META.json RESULTS.json OUT.json")
