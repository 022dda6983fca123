#!/usr/bin/python3
"""Recorder integration tests: the real recorder process and rec_test_pub processes on a private
DDS domain over loopback.  Usage (ctest runs these):
    recorder_test.py SCENARIO --build DIR --source DIR --domain N
SCENARIO: roundtrip | kill9 | corrupt | diskfull | unwritable | python | replay | mcap
~490 lines, one file: every scenario is a few steps on the shared recorder and publisher helpers.
"""
import argparse
import csv
import json
import os
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time

ARGS = None


def fail(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


# Every process this test started: stopped in main()'s finally, so a failed check leaves no
# recorder behind on the domain (a stray one matches the next run's publishers before its own
# recorder does, and that run loses its first samples).
STARTED = []


def check(cond, msg):
    if not cond:
        fail(msg)
    print("ok: " + msg)


def paths():
    b, s = os.path.abspath(ARGS.build), os.path.abspath(ARGS.source)
    return {
        "recorder": os.path.join(b, "bin", "recorder"),
        "log": os.path.join(b, "bin", "hexapod-log"),
        "pub": os.path.join(b, "tests", "rec_test_pub"),
        "config": os.path.join(s, "deploy", "services", "recorder.pbtxt"),
        "qos": os.path.join(s, "deploy", "qos", "recorder.xml"),
        "pyreader": os.path.join(s, "tools", "hexapod_log_read.py"),
    }


def write_config(work, **overrides):
    """A recorder config for this test (absolute paths, test-sized segments)."""
    p = paths()
    fields = {
        "reader_profile": '"recorder.reader"',
        "output_dir": '"%s"' % os.path.join(work, "rec"),
        "flush_interval_s": "0.2",
        "segment_max_mb": "64",
        "retry_interval_s": "0.5",
    }
    fields.update({k: str(v) for k, v in overrides.items()})
    cfg = os.path.join(work, "recorder.pbtxt")
    with open(cfg, "w") as f:
        f.write("# written by recorder_test.py\n")
        f.write('common { domain_id: %d qos_profile_file: "%s" participant_profile: "recorder.participant"\n'
                '         heartbeat_hz: 10 realtime_priority: 5 }\n' % (ARGS.domain, p["qos"]))
        for k, v in fields.items():
            f.write("%s: %s\n" % (k, v))
    return cfg


def start_recorder(work, cfg, extra=(), preexec=None):
    p = paths()
    log = open(os.path.join(work, "recorder.log"), "w")
    proc = subprocess.Popen([p["recorder"], "--config", cfg] + list(extra), stdout=log,
                            stderr=subprocess.STDOUT, preexec_fn=preexec)
    STARTED.append(proc)
    time.sleep(0.5)
    check(proc.poll() is None, "recorder started (pid %d)" % proc.pid)
    return proc


def publish(work, topic, count, rate=1000, profile="replay.writer", truth=None, wait=True):
    p = paths()
    cmd = [p["pub"], "--domain", str(ARGS.domain), "--profile", p["qos"], "--topic", topic,
           "--count", str(count), "--rate", str(rate), "--writer-profile", profile]
    if truth:
        cmd += ["--truth", truth]
    proc = subprocess.Popen(cmd)
    STARTED.append(proc)
    if wait:
        rc = proc.wait(timeout=120)
        check(rc == 0, "publisher on %s exited 0 (exit status %d)" % (topic, rc))
    return proc


def stop_recorder(proc, expect_rc=0):
    proc.send_signal(signal.SIGTERM)
    rc = proc.wait(timeout=30)
    check(rc == expect_rc, "recorder exit code %d (expected %d)" % (rc, expect_rc))


def log_info(recdir):
    r = subprocess.run([paths()["log"], "info", recdir, "--json"], capture_output=True, text=True, timeout=120)
    return r.returncode, json.loads(r.stdout.strip().splitlines()[-1]), r.stderr


def export_csv(recdir, topic, work, fields=None):
    out = os.path.join(work, "export.csv")
    cmd = [paths()["log"], "export", recdir, "--topic", topic, "-o", out, "--no-progress"]
    if fields:
        cmd += ["--fields", fields]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    check(r.returncode == 0, "export of %s exit 0 (%s)" % (topic, r.stderr.strip()))
    with open(out) as f:
        rows = list(csv.reader(f))
    header = [h.split(" (")[0] for h in rows[0]]
    return header, rows[1:]


def topic_stats(info, topic):
    for t in info["topics"]:
        if t["topic"] == topic:
            return t
    fail("topic %s not in hexapod-log info" % topic)


# ------------------------------------------------------------------ scenarios

def roundtrip(work):
    cfg = write_config(work, gettid_cache="true")
    rec = start_recorder(work, cfg)
    truth = os.path.join(work, "truth.csv")
    a = publish(work, "rectest/A", 3000, truth=truth, wait=False)
    b = publish(work, "rectest/B", 3000, wait=False)
    check(a.wait(timeout=120) == 0 and b.wait(timeout=120) == 0, "two 1 kHz publishers done")
    time.sleep(0.5)
    stop_recorder(rec)
    recdir = os.path.join(work, "rec")
    rc, info, err = log_info(recdir)
    check(rc == 0, "hexapod-log info exit 0")
    check(info["corrupt"] == 0 and info["truncated_tail"] == 0, "no damaged records after a clean stop")
    for t in ("rectest/A", "rectest/B"):
        st = topic_stats(info, t)
        check(st["samples"] == 3000, "%s: 3000 samples recorded (got %d)" % (t, st["samples"]))
        check(st["gaps"] == 0 and st["missing"] == 0, "%s: zero gaps" % t)
        check(st["decodable"], "%s decodable from the TypeObject stored in the file" % t)
    check(info["gaps"] == 0 and info["sample_lost"] == 0 and info["dropped"] == 0, "no gaps, losses or drops")
    check(all(f["closed"] for f in info["files"]), "every segment closed cleanly")
    # The gettid cache (services/recorder/gettid_cache.hpp, switched on above) redirects only
    # libfastrtps's syscall slot: a wrong cached id would trip Fast DDS's own WriterProxy asserts
    # (get_mutex_owner() == get_thread_id()) and abort the recorder in this reliable run. The
    # executable replaces no libc symbol.
    with open(os.path.join(work, "recorder.log")) as f:
        check("gettid cache on" in f.read(), "the gettid cache was active (recorder log)")
    nm = subprocess.run(["nm", "-D", "--defined-only", paths()["recorder"]], capture_output=True, text=True)
    check(nm.returncode == 0 and not any(l.split()[-1:] == ["syscall"] for l in nm.stdout.splitlines()),
          "the recorder does not export a syscall() of its own")
    # Export round trip: exactly the published values.
    header, rows = export_csv(recdir, "rectest/A", work)
    with open(truth) as f:
        trows = list(csv.reader(f))
    theader, trows = trows[0], trows[1:]
    check(len(rows) == len(trows) == 3000, "export has 3000 rows")
    idx = [header.index(c) for c in theader]
    mismatches = 0
    for r, t in zip(rows, trows):
        got = [r[i] for i in idx]
        if got != t:
            # Text differs only if the values differ: compare as numbers where numeric.
            for g, e in zip(got, t):
                try:
                    same = float(g) == float(e)
                except ValueError:
                    same = g == e
                if not same:
                    mismatches += 1
                    if mismatches < 5:
                        print("mismatch:", g, e, file=sys.stderr)
    check(mismatches == 0, "exported values equal the published values exactly (%d fields)" % (len(idx) * 3000))
    extra_col = header.index("extra[]")
    check(rows[2][extra_col] == "30 31 32", "sequence field exported in one cell")
    check(rows[0][header.index("sequence")] == "1", "writer sequence numbers start at 1")
    # JSON lines export.
    out = subprocess.run([paths()["log"], "export", recdir, "--topic", "rectest/A", "--format", "jsonl",
                          "--fields", "counter,value_m", "--no-progress"], capture_output=True, text=True, timeout=60)
    lines = out.stdout.splitlines()
    check(json.loads(lines[0])["_header"]["units"]["value_m[0]"] == "m", "JSON header carries units")
    first = json.loads(lines[1])
    check(first["counter"] == 1 and repr(first["value_m[0]"]) == trows[0][1], "JSON values round trip")
    python_reader(recdir, 6000)


def python_reader(recdir, expected):
    r = subprocess.run(["/usr/bin/python3", paths()["pyreader"], recdir, "--json"], capture_output=True,
                       text=True, timeout=60)
    check(r.returncode == 0, "python3-protobuf reader runs (%s)" % r.stderr.strip()[-300:])
    out = json.loads(r.stdout)
    topics = out["topics"]
    check(out["type_bytes"].get("rectest::RecSample", 0) > 0, "python reader sees the stored TypeObject of the test type")
    got = sum(n for t, n in topics.items() if t.startswith("rectest/"))
    check(got == expected, "python reader counts %d test samples (got %d)" % (expected, got))
    check(topics.get("hexapod/Health/recorder", 0) > 0, "the recorder's own Health heartbeat is in the recording")


def python(work):
    cfg = write_config(work)
    rec = start_recorder(work, cfg)
    publish(work, "rectest/Py", 500)
    time.sleep(0.3)
    stop_recorder(rec)
    python_reader(os.path.join(work, "rec"), 500)


def kill9(work):
    flush = 0.2
    cfg = write_config(work, segment_max_mb=0.05, flush_interval_s=flush)
    rec = start_recorder(work, cfg)
    pub = publish(work, "rectest/K", 6000, wait=False)
    time.sleep(3.0)
    kill_ns = time.time_ns()
    os.kill(rec.pid, signal.SIGKILL)
    rec.wait(timeout=10)
    check(pub.wait(timeout=60) == 0, "publisher finished after the recorder was killed")
    recdir = os.path.join(work, "rec")
    rc, info, err = log_info(recdir)
    check(rc == 0 and info["corrupt"] == 0, "hexapod-log info reads every segment after kill -9 (%s)" % err.strip())
    check(len(info["files"]) > 3, "segments rotated (%d segments)" % len(info["files"]))
    st = topic_stats(info, "rectest/K")
    check(st["gaps"] == 0, "recorded sequence numbers are contiguous")
    check(not info["files"][-1]["closed"], "the last segment is reported as not closed")
    header, rows = export_csv(recdir, "rectest/K", work, fields="counter,stamp_ns")
    last_stamp = int(rows[-1][header.index("stamp_ns")])
    lost_s = (kill_ns - last_stamp) * 1e-9
    print("samples recorded %d, newest recorded sample %.3f s before the kill" % (len(rows), lost_s))
    check(int(rows[-1][header.index("counter")]) == len(rows), "samples 1..N all present")
    # + 0.25 s: the writer thread wake-up (10 ms) and scheduling on a loaded 2-vCPU machine.
    check(lost_s <= flush + 0.25, "loss within the flush interval (%.3f s <= %.2f s + 0.25 s)" % (lost_s, flush))


def corrupt(work):
    cfg = write_config(work)
    rec = start_recorder(work, cfg)
    publish(work, "rectest/C", 2000, rate=2000)
    time.sleep(0.3)
    stop_recorder(rec)
    recdir = os.path.join(work, "rec")
    seg = sorted(n for n in os.listdir(recdir) if n.endswith(".hxr"))[0]
    damaged = os.path.join(work, "damaged.hxr")
    shutil.copy(os.path.join(recdir, seg), damaged)
    size = os.path.getsize(damaged)
    with open(damaged, "r+b") as f:
        f.seek(size // 2)
        b = f.read(1)
        f.seek(size // 2)
        f.write(bytes([b[0] ^ 0xFF]))
    rc, info, err = log_info(damaged)
    check(rc == 3, "info exits 3 on a corrupted file")
    check(info["corrupt"] == 1, "one damaged record reported")
    issue = info["issues"][0]
    check(issue["file"] == damaged and size // 2 - 400 < issue["offset"] <= size // 2,
          "error names the file and the offset (%s)" % issue["message"])
    check(damaged in err and ("offset %d" % issue["offset"]) in err, "stderr names file and offset: " + err.strip())
    st = topic_stats(info, "rectest/C")
    check(st["samples"] == 1999, "every other record still read (1999 of 2000)")
    check(st["gaps"] == 1 and st["missing"] == 1, "the lost record shows as a gap of 1")
    # A truncated copy: read up to the last whole record.
    cut = os.path.join(work, "cut.hxr")
    shutil.copy(os.path.join(recdir, seg), cut)
    with open(cut, "r+b") as f:
        f.truncate(size - 150)
    rc, info, err = log_info(cut)
    check(rc == 0 and info["truncated_tail"] == 1 and info["corrupt"] == 0, "truncated file: a truncated tail, not corruption")
    check(topic_stats(info, "rectest/C")["samples"] >= 1997, "truncated file read up to its last whole record")


def diskfull(work):
    limit = 300 * 1024
    cfg = write_config(work, retry_interval_s=0.5)

    def small_disk():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    rec = start_recorder(work, cfg, preexec=small_disk)
    publish(work, "rectest/D", 4000, rate=2000)
    time.sleep(1.0)
    check(rec.poll() is None, "recorder still running after the disk filled")
    stop_recorder(rec, expect_rc=1)
    with open(os.path.join(work, "recorder.log")) as f:
        log = f.read()
    check("File too large" in log and "kept intact" in log, "clear error in the recorder log")
    check("FAULT" in log, "recorder reported FAULT (Health state)")
    recdir = os.path.join(work, "rec")
    rc, info, err = log_info(recdir)
    check(rc == 0 and info["corrupt"] == 0, "the data on disk is intact (no damaged records)")
    st = topic_stats(info, "rectest/D")
    check(1000 < st["samples"] < 4000, "recorded what fitted (%d samples)" % st["samples"])
    # The recorder resumes in a new segment (the limit is per file): the samples it could not
    # write are a reported gap, and the DROPPED event counts exactly them.
    check(len(info["files"]) >= 2, "recording resumed in a new segment after the error")
    check(st["missing"] > 0 and info["dropped"] == info["missing"],
          "lost samples reported: DROPPED %d == missing sequence numbers %d (all topics, Health included)"
          % (info["dropped"], info["missing"]))
    check(info["errors"] >= 1, "the write error is recorded as an event")


def unwritable(work):
    blocker = os.path.join(work, "a-file")
    open(blocker, "w").close()
    cfg = write_config(work, output_dir='"%s"' % os.path.join(blocker, "rec"))
    rec = start_recorder(work, cfg, extra=["--seconds", "2s"])
    rc = rec.wait(timeout=30)
    with open(os.path.join(work, "recorder.log")) as f:
        log = f.read()
    check(rc == 1, "recorder exits 1 when it could not record")
    check("cannot create recording directory" in log and blocker in log, "clear error naming the directory")


def replay(work):
    """hexapod-log replay publishes a recording back (raw payloads, recorded type names); a
    second recorder records it; both exports carry the same decoded values."""
    cfg = write_config(work)
    rec = start_recorder(work, cfg)
    publish(work, "rectest/R", 1000)
    time.sleep(0.3)
    stop_recorder(rec)
    first = os.path.join(work, "rec")
    os.rename(first, os.path.join(work, "first"))
    first = os.path.join(work, "first")
    rec = start_recorder(work, cfg)
    r = subprocess.run([paths()["log"], "replay", first, "--domain", str(ARGS.domain), "--speed", "4",
                        "--topics", "rectest/*", "--profile", paths()["qos"]],
                       capture_output=True, text=True, timeout=60)
    check(r.returncode == 0, "hexapod-log replay exit 0 (%s)" % (r.stdout + r.stderr).strip()[-300:])
    time.sleep(0.5)
    stop_recorder(rec)
    h1, rows1 = export_csv(first, "rectest/R", work)
    h2, rows2 = export_csv(os.path.join(work, "rec"), "rectest/R", work)
    check(len(rows2) == len(rows1) == 1000, "replayed all 1000 samples (got %d)" % len(rows2))
    start = h1.index("counter")
    check([r[start:] for r in rows1] == [r[start:] for r in rows2], "replayed values identical")
    t1 = float(rows1[-1][0]) - float(rows1[0][0])
    t2 = float(rows2[-1][0]) - float(rows2[0][0])
    check(0.15 < t2 / t1 < 0.8, "replay at 4x speed kept the timing (%.3f s -> %.3f s)" % (t1, t2))


def recorded_samples(recdir):
    """Per topic, every sample of the recording as (sequence, reception_ns, source_ns, payload),
    read by the Python reader (tools/hexapod_log_read.py), not by hexapod-log."""
    sys.path.insert(0, os.path.dirname(paths()["pyreader"]))
    import hexapod_log_read as hlr
    pb = hlr.load_schema()
    out = {}
    for seg in hlr.segments(recdir):
        for _, rec in hlr.read_records(seg, pb):
            if rec.WhichOneof("body") == "sample":
                s = rec.sample
                out.setdefault(s.topic, []).append((s.sequence, s.reception_ns, s.source_ns, s.payload))
    return out


def mcap_reader(work):
    """@mcap/core at the version pinned in tests/integration/mcap/package-lock.json, installed
    with npm ci into <build>/npm (never into the source tree), with the reading script."""
    src = os.path.join(os.path.abspath(ARGS.source), "tests", "integration", "mcap")
    dst = os.path.join(os.path.abspath(ARGS.build), "npm")
    os.makedirs(dst, exist_ok=True)
    stale = False
    for f in ("package.json", "package-lock.json", "read_mcap.mjs"):
        a, b = os.path.join(src, f), os.path.join(dst, f)
        with open(a, "rb") as fa:
            new = fa.read()
        old = None
        if os.path.exists(b):
            with open(b, "rb") as fb:
                old = fb.read()
        if old != new:
            stale = stale or f != "read_mcap.mjs"
            with open(b, "wb") as fb:
                fb.write(new)
    if stale or not os.path.isdir(os.path.join(dst, "node_modules", "@mcap", "core")):
        r = subprocess.run(["npm", "ci", "--no-audit", "--no-fund", "--ignore-scripts"], cwd=dst,
                           capture_output=True, text=True, timeout=300)
        check(r.returncode == 0, "npm ci of the pinned @mcap/core into %s (%s)" % (dst, r.stderr.strip()[-300:]))
    return os.path.join(dst, "read_mcap.mjs")


def mcap(work):
    """hexapod-log's verbs on a fresh recording (topics, fields, errors that list the real names,
    plots), then export --format mcap read back by @mcap/core: every sample of every topic, with
    its bytes, times and sequence, under an omgidl schema and cdr channel."""
    cfg = write_config(work)
    rec = start_recorder(work, cfg)
    a = publish(work, "rectest/M1", 600, wait=False)
    b = publish(work, "rectest/M2", 400, wait=False)
    check(a.wait(timeout=120) == 0 and b.wait(timeout=120) == 0, "two publishers done")
    time.sleep(0.3)
    stop_recorder(rec)
    recdir = os.path.join(work, "rec")
    log = paths()["log"]

    def run(*args):
        return subprocess.run([log] + list(args), capture_output=True, text=True, timeout=120)

    r = run("topics", recdir)
    check(r.returncode == 0 and "rectest/M1" in r.stdout and "rectest::RecSample" in r.stdout,
          "topics lists rectest/M1 with its type")
    m1 = [l for l in r.stdout.splitlines() if l.startswith("rectest/M1 ")][0].split()
    check(m1[2] == "600", "topics counts 600 samples of rectest/M1 (%s)" % m1[2])
    r = run("fields", recdir, "rectest/M1")
    rows = {l.split()[0]: l for l in r.stdout.splitlines()[2:] if l.strip()}
    check(r.returncode == 0 and "value_m[0]" in rows and " m " in rows["value_m[0]"] + " ",
          "fields lists value_m[0] in m")
    check(rows["position_m[2]"].rstrip().endswith(" z"), "fields: position_m[2] is plotted as z")
    check("double" in rows["value_m[0]"] and "string<32>" in rows["label"], "fields: IDL types")
    r = run("export", recdir, "--topic", "rectest/M11", "--no-progress")
    check(r.returncode == 1 and "rectest/M1, rectest/M2" in r.stderr,
          "a wrong topic exits 1 listing the real ones, closest first (%s)" % r.stderr.strip())
    r = run("export", recdir, "--topic", "rectest/M1", "--fields", "value_n", "--no-progress")
    check(r.returncode == 1 and "value_m" in r.stderr.split("closest first")[1][:40],
          "a wrong field exits 1 listing the real ones, closest first (%s)" % r.stderr.strip())
    r = run("fields", recdir, "rectest/M3")
    check(r.returncode == 1 and "rectest/M1" in r.stderr, "fields of a wrong topic exits 1")
    empty = os.path.join(work, "empty")
    os.makedirs(empty)
    for verb in ("info", "topics", "export", "plot"):
        r = run(verb, empty, "--topic", "x", "--fields", "x") if verb in ("export", "plot") else run(verb, empty)
        check(r.returncode == 1 and "not a recording" in r.stderr,
              "%s on a folder without recorder files exits 1 (%s)" % (verb, r.stderr.strip()))
    r = run("info", cfg)
    check(r.returncode == 1 and "not a recording" in r.stderr, "info on a file that is no segment exits 1")
    png = os.path.join(work, "m1.png")
    r = run("plot", recdir, "--topic", "rectest/M1", "--fields", "position_m,ratio", "-o", png,
            "--unit", "mm")
    check(r.returncode == 0 and r.stdout.strip() == png and os.path.getsize(png) > 1000,
          "plot writes the file and prints its path (%s)" % (r.stdout + r.stderr).strip())
    check("4 panels" in r.stderr and "source time" in r.stderr, "one panel per field, source time on x")
    r = run("plot", recdir, "--topic", "rectest/M1", "--fields", "position_m", "--unit", "mm,parsec")
    check(r.returncode == 2 and "parsec" in r.stderr and "arcsec" in r.stderr, "a wrong --unit exits 2 listing units")

    out = os.path.join(work, "rec.mcap")
    r = run("export", recdir, "--format", "mcap", "-o", out)
    check(r.returncode == 0, "export --format mcap exit 0 (%s)" % r.stderr.strip())
    script = mcap_reader(work)
    r = subprocess.run(["node", script, out], capture_output=True, text=True, timeout=300)
    check(r.returncode == 0, "@mcap/core reads the file (%s)" % r.stderr.strip()[-500:])
    got = json.loads(r.stdout)
    check(got["footer"] and got["header"]["library"].startswith("hexapod-log"), "header and footer read")
    want = recorded_samples(recdir)
    channels = {c["topic"]: c for c in got["channels"]}
    check(sorted(channels) == sorted(want), "one channel per recorded topic (%s)" % sorted(channels))
    for topic, samples in sorted(want.items()):
        c = channels[topic]
        check(c["message_encoding"] == "cdr" and c["schema"]["encoding"] == "omgidl",
              "%s: cdr messages under an omgidl schema" % topic)
        check(len(c["messages"]) == len(samples) == got["indexed"]["counts"].get(topic),
              "%s: %d messages, stream and indexed read (%d, %s)" % (
                  topic, len(samples), len(c["messages"]), got["indexed"]["counts"].get(topic)))
        same = all(m["data"] == p.hex() and int(m["log_time"]) == rx and int(m["publish_time"]) == src
                   and m["sequence"] == seq for m, (seq, rx, src, p) in zip(c["messages"], samples))
        check(same, "%s: every message's CDR bytes, times and sequence equal the recording's" % topic)
        check(c["decoded"] == len(samples),
              "%s: Foxglove's omgidl parser and CDR reader decode every message (%d)" % (topic, c["decoded"]))
    s = channels["rectest/M1"]["schema"]
    check(s["name"] == "rectest::RecSample" and "module rectest" in s["data"]
          and "double value_m[3];" in s["data"] and "sequence<long, 8> extra;" in s["data"],
          "the schema is the stored type as IDL")
    first = channels["rectest/M1"]["first"]
    check(first["counter"] == 1 and first["label"] == "s1" and len(first["value_m"]) == 3,
          "the first decoded sample is the first published (%s)" % json.dumps(first)[:200])
    check(int(got["indexed"]["message_count"]) == sum(len(v) for v in want.values()),
          "summary statistics count every message")


def main():
    global ARGS
    ap = argparse.ArgumentParser()
    ap.add_argument("scenario")
    ap.add_argument("--build", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--domain", type=int, required=True)
    ap.add_argument("--keep", action="store_true")
    ARGS = ap.parse_args()
    work = tempfile.mkdtemp(prefix="hexapod-rec-%s-" % ARGS.scenario)
    try:
        {"roundtrip": roundtrip, "kill9": kill9, "corrupt": corrupt, "diskfull": diskfull,
         "unwritable": unwritable, "python": python, "replay": replay,
         "mcap": mcap}[ARGS.scenario](work)
        print("PASS " + ARGS.scenario)
    finally:
        for proc in STARTED:
            if proc.poll() is None:
                proc.kill()
                proc.wait(timeout=10)
        if not ARGS.keep:
            shutil.rmtree(work, ignore_errors=True)
        else:
            print("kept " + work)


if __name__ == "__main__":
    main()
