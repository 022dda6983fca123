#!/usr/bin/python3
"""The page's lag behind DDS, two versions of the page in one session (a benchmark, not a ctest).

Starts the system with `hexapod-run --hold` (its console serves this tree's page) and a second
hexapod-console on the same domain serving --before-www (e.g. an older page from git), opens each
in turn in one headless Chromium, rounds interleaved (ABBA), and prints per round and as medians
over the rounds the hops console_browser.py prints (lag_parts: dds, hold, wire, js, paint, shown)
and the lag when the page has handled the frame. The page must record consoleStats.parts (since
434e447). The machine's floor (hexapod-run's timer probe) is printed last.

  git show 434e447:services/console/www/console.js > /tmp/old/console.js   # (and index.html, console.css)
  flock /work/wt/_itest.lock /usr/bin/python3 tests/integration/console/page_lag_ab.py \\
      --bin build/bin --before-www /tmp/old --domain 204 --rounds 6
"""
import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from console_browser import free_port, lag_parts, percentile, wait_for  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", required=True)
    ap.add_argument("--before-www", required=True, help="the other page's folder")
    ap.add_argument("--out", default="/tmp/console-page-ab")
    ap.add_argument("--domain", type=int, default=204)
    ap.add_argument("--clock", default="realtime")
    ap.add_argument("--rounds", type=int, default=6)
    ap.add_argument("--seconds", type=float, default=5)
    args = ap.parse_args()
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    repo = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
    bin_dir = os.path.abspath(args.bin)
    log_dir = os.path.join(os.path.abspath(args.out), "run")
    shutil.rmtree(log_dir, ignore_errors=True)
    os.makedirs(log_dir + "/before")
    run = subprocess.Popen(
        [os.path.join(bin_dir, "hexapod-run"), "--domain", str(args.domain), "--hold", "900s",
         "--log-dir", log_dir, "--console-port", str(free_port()), "--clock", args.clock,
         "--no-cpu-plan"], stdout=open(os.path.join(args.out, "hexapod-run.out"), "w"),
        stderr=subprocess.STDOUT)
    before = subprocess.Popen(
        [os.path.join(bin_dir, "hexapod-console"), "--config",
         os.path.join(repo, "deploy", "services", "console.pbtxt"), "--domain", str(args.domain),
         "--port", str(free_port()), "--www", os.path.abspath(args.before_www), "--log-dir",
         log_dir + "/before", "--clock", args.clock],
        stdout=open(os.path.join(args.out, "before.out"), "w"), stderr=subprocess.STDOUT)
    driver = None

    def url_of(d):
        def ready():
            try:
                with open(os.path.join(d, "console.url")) as f:
                    return f.readline().strip()
            except OSError:
                return None
        return wait_for(f"{d}/console.url", ready, 60)
    try:
        urls = {"after": url_of(log_dir), "before": url_of(log_dir + "/before")}
        opts = webdriver.ChromeOptions()
        for a in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage",
                  "--window-size=1500,1100", "--disable-3d-apis", "--disable-gpu"):
            opts.add_argument(a)
        opts.binary_location = shutil.which("chromium") or "/usr/bin/chromium"
        driver = webdriver.Chrome(
            service=Service(shutil.which("chromedriver") or "/usr/bin/chromedriver"),
            options=opts)
        results = {"before": [], "after": []}
        for r in range(args.rounds):
            for v in (("before", "after") if r % 2 == 0 else ("after", "before")):
                driver.get(urls[v])
                wait_for("frames", lambda: driver.execute_script(
                    "return window.consoleStats.frames") > 30, 30)
                time.sleep(1)
                p0 = driver.execute_script(
                    "const p = window.consoleStats.parts; return p.length ? p[p.length-1].arrived : 0")
                n0 = driver.execute_script("return window.consoleStats.lags.length")
                time.sleep(args.seconds)
                s = driver.execute_script("return window.consoleStats")
                parts = [p for p in s["parts"] if p["arrived"] > p0 and p["shown"]]
                f = lag_parts(parts)
                f["frames_per_s"] = round(len(parts) / args.seconds, 1)
                w = s["lags"][n0:]
                f["handled_lag_p50_ms"] = round(percentile(w, 50), 2)
                f["handled_lag_p99_ms"] = round(percentile(w, 99), 2)
                results[v].append(f)
                print(r, v, json.dumps(f), flush=True)
        for v, fs in results.items():
            print("median", v, json.dumps(
                {k: round(percentile([f.get(k, float("nan")) for f in fs], 50), 2) for k in fs[0]}))
        return 0
    finally:
        if driver is not None:
            driver.quit()
        for p in (before, run):
            p.send_signal(signal.SIGINT)
        for p in (before, run):
            try:
                p.wait(30)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        with open(os.path.join(args.out, "hexapod-run.out")) as f:
            for line in f:
                if "machine floor" in line:
                    print(line.strip())


if __name__ == "__main__":
    sys.exit(main())
