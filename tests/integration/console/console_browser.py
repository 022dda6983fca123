#!/usr/bin/python3
"""The operator console in a real browser (ctest console_browser, labels console;integration).

Starts the system in simulation with `hexapod-run --hold` (lockstep, its console on a free port),
reads <log-dir>/console.url, opens the page in headless Chromium (Debian's chromium and
chromium-driver, through python3-selenium) and checks: the pose updates; a move from the target
fields (one axis set from its jog slider) is acknowledged and the estimated pose reaches the
target; a move outside the workspace is refused with the planner's reason and nothing moves; the
recording browser plots the estimate's x from a recorder run through the move (the recorder
started by this script into the console's recordings_dir) and refuses a file that is not there
with 400; the page without the token is read-only and says so; no JavaScript console error.
Takes screenshots into --out and prints the page's lag behind DDS as one JSON line (figures, not
asserted): the pose's age since its sensor sample when the page has handled the frame (lag_*)
and at the rendering update that paints it (shown_*), each hop's p50/p99 (lag_parts) and
hexapod-run's timer floor (floor_*). Exit 77 (skipped) without chromium.

  /usr/bin/python3 console_browser.py --bin build/bin --out /tmp/console-test --domain 205
"""
import argparse
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request

SKIP = 77


T0 = time.monotonic()


def log(msg):
    print(f"console_browser: {time.monotonic() - T0:6.1f} s: {msg}", flush=True)


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def wait_for(what, pred, timeout, poll=0.1):
    until = time.monotonic() + timeout
    last = None
    while time.monotonic() < until:
        last = pred()
        if last:
            return last
        time.sleep(poll)
    raise AssertionError(f"timed out after {timeout} s waiting for {what} (last: {last!r})")


def percentile(v, p):
    v = sorted(v)
    return v[min(len(v) - 1, int(round(p / 100 * (len(v) - 1))))] if v else float("nan")


def lag_parts(parts):
    """Where the lag goes (ms, p50 and p99 of each hop), from the page's per-frame times: the
    sensor sample to the console's reader (dds), held until the console's tick (hold), the
    console's frame to the page's handler (wire: the server's send, the socket, the browser's
    network process and the page's task queue), the page's handling (js) and on to the next
    rendering update that paints it (paint); shown: the sensor sample to that update."""
    hops = {"dds": ("src", "recv"), "hold": ("recv", "built"), "wire": ("built", "arrived"),
            "js": ("arrived", "handled"), "paint": ("handled", "shown"), "shown": ("src", "shown")}
    out = {}
    for name, (a, b) in hops.items():
        v = [p[b] - p[a] for p in parts if p.get(a) and p.get(b)]
        if not v:
            continue
        out[f"{name}_p50_ms"] = round(percentile(v, 50), 2)
        out[f"{name}_p99_ms"] = round(percentile(v, 99), 2)
    if parts:
        out["shown_max_ms"] = round(max(p["shown"] - p["src"] for p in parts), 2)
    return out



def interrupt(proc, timeout_s):
    """SIGINT to a process we started that still runs; SIGKILL after timeout_s."""
    if proc.poll() is not None:
        return
    proc.send_signal(signal.SIGINT)
    try:
        proc.wait(timeout_s)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--domain", type=int, default=205)
    ap.add_argument("--hold", default="150s")
    ap.add_argument("--clock", default="lockstep")
    ap.add_argument("--webgl", action="store_true",
                    help="WebGL through SwiftShader (slow on a loaded VM); default: the page's "
                         "2-D canvas view")
    args = ap.parse_args()
    args.bin = os.path.abspath(args.bin)
    args.out = os.path.abspath(args.out)
    repo = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))

    chromium = shutil.which("chromium") or "/usr/bin/chromium"
    driver_exe = shutil.which("chromedriver") or "/usr/bin/chromedriver"
    if not (os.access(chromium, os.X_OK) and os.access(driver_exe, os.X_OK)):
        print("console_browser: SKIP: no chromium / chromedriver (tools/setup installs them)")
        return SKIP
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
        from selenium.webdriver.common.by import By
    except ImportError:
        print("console_browser: SKIP: no python3-selenium (tools/setup installs it)")
        return SKIP

    os.makedirs(args.out, exist_ok=True)
    log_dir = os.path.join(args.out, "run")
    shutil.rmtree(log_dir, ignore_errors=True)
    port = free_port()
    run_out = open(os.path.join(args.out, "hexapod-run.out"), "w")
    run = subprocess.Popen(
        [os.path.join(args.bin, "hexapod-run"), "--domain", str(args.domain), "--hold", args.hold,
         "--log-dir", log_dir, "--console-port", str(port), "--clock", args.clock,
         "--no-cpu-plan"], stdout=run_out, stderr=subprocess.STDOUT, cwd=args.out)
    rec = None
    rec_dir = os.path.join(log_dir, "recordings")  # the console's recordings_dir, from out
    driver = None
    errors = []
    figures = {}
    try:
        url_file = os.path.join(log_dir, "console.url")

        def url_ready():
            if run.poll() is not None:
                raise AssertionError(f"hexapod-run exited with {run.returncode} "
                                     f"(see {args.out}/hexapod-run.out)")
            try:
                with open(url_file) as f:
                    return f.readline().strip()
            except OSError:
                return None
        url = wait_for("console.url", url_ready, 60)
        assert "token=" in url, url
        log(f"{url_file}: {url}")

        opts = webdriver.ChromeOptions()
        for a in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage",
                  "--window-size=1500,1100"):
            opts.add_argument(a)
        gl = (("--use-angle=swiftshader", "--enable-unsafe-swiftshader") if args.webgl
              else ("--disable-3d-apis", "--disable-gpu"))
        for a in gl:
            opts.add_argument(a)
        opts.binary_location = chromium
        opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
        driver = webdriver.Chrome(service=Service(driver_exe), options=opts)
        log("chromium started")

        def check_console():
            for e in driver.get_log("browser"):
                if e.get("level") == "SEVERE":
                    errors.append(e.get("message"))

        def text(testid):
            return driver.execute_script(
                "const e = document.querySelector(`[data-testid=\"${arguments[0]}\"]`);"
                "return e ? e.innerText : null;", testid)

        def number(testid):
            try:
                return float(text(testid))
            except (TypeError, ValueError):
                return None

        def pose():  # one round trip to the page for the six numbers
            texts = driver.execute_script(
                "return ['x','y','z','rx','ry','rz'].map((a) => "
                "document.querySelector(`[data-testid=\"pose-${a}\"]`).textContent);")
            out = []
            for t in texts:
                try:
                    out.append(float(t))
                except ValueError:
                    out.append(None)
            return out

        def stats():
            return driver.execute_script("return window.consoleStats")

        driver.get(url)
        for tid in ("pose-x", "pose-rz", "state", "target-x", "target-rz", "enable-button",
                    "move-button", "home-button", "stop-button", "abort-button", "ack", "canvas"):
            driver.find_element(By.CSS_SELECTOR, f'[data-testid="{tid}"]')
        log("page loaded")
        # hexapod-run --hold enables the hexapod before it holds.
        wait_for("HEXAPOD_ENABLED_IDLE", lambda: text("state") == "HEXAPOD_ENABLED_IDLE", 40)
        log("HEXAPOD_ENABLED_IDLE")
        wait_for("a numeric pose", lambda: all(v is not None for v in pose()), 10)
        assert "read-only" not in text("mode"), text("mode")
        # The recorder through the move, for the recording browser below.
        rec = subprocess.Popen(
            [os.path.join(args.bin, "recorder"), "--config",
             os.path.join(repo, "deploy", "services", "recorder.pbtxt"), "--domain",
             str(args.domain), "--output", rec_dir, "--clock", args.clock, "--cpus", "any",
             "--log-dir", log_dir],
            stdout=open(os.path.join(args.out, "recorder.out"), "w"), stderr=subprocess.STDOUT)

        def recording():
            if rec.poll() is not None:
                raise AssertionError(f"recorder exited with {rec.returncode}")
            return any(n.endswith(".hxr") for _, _, fs in os.walk(rec_dir) for n in fs)
        wait_for("the recorder's first segment", recording, 20)
        time.sleep(1.0)  # its readers matched (the recorder discovers the topics)
        f0 = stats()["frames"]
        seq0 = stats()["lastSeq"]
        time.sleep(1.0)
        s1 = stats()
        assert s1["frames"] > f0 and s1["lastSeq"] > seq0, f"the pose does not update: {s1}"
        log(f"pose updates: {s1['frames'] - f0} frames in 1 s, "
              f"renderer {s1['renderer']}")

        # A move from the target fields; rz from its jog slider.
        target = {"x": 60.0, "y": -40.0, "z": 25.0, "rx": 0.0, "ry": 4.0, "rz": 0.0}
        for a, v in target.items():
            el = driver.find_element(By.CSS_SELECTOR, f'[data-testid="target-{a}"]')
            el.clear()
            el.send_keys(str(v))
        driver.execute_script(
            "const s = document.querySelector('[data-testid=\"jog-rz\"]');"
            "s.value = '12'; s.dispatchEvent(new Event('input'));")
        target["rz"] = float(driver.find_element(
            By.CSS_SELECTOR, '[data-testid="target-rz"]').get_attribute("value"))
        assert abs(target["rz"] - 12) < 1e-9, target
        driver.find_element(By.CSS_SELECTOR, '[data-testid="move-button"]').click()
        ack = wait_for("ACK_COMPLETED", lambda: "ACK_COMPLETED" in text("ack") and text("ack"), 40)
        acks = text("acks")
        assert "CMD_MOVE_ABSOLUTE" in acks and "ACK_ACCEPTED" in acks, acks
        log(f"move acks: {acks.splitlines()[:2]}")

        def reached():
            p = pose()
            err = [abs(p[i] - v) for i, v in enumerate(target.values())]
            return max(err) < 2.0 and err  # um / arcsec; in-position tolerance 1 um, 0.2 arcsec
        err = wait_for("the pose at the target", reached, 10)
        log(f"at the target, |pose - target| max {max(err):.3f} (um / arcsec)")
        time.sleep(0.5)
        rec.send_signal(signal.SIGINT)  # the segment closed before the page reads it
        assert rec.wait(20) == 0, f"recorder exit {rec.returncode} (see {args.out}/recorder.out)"

        # Outside the workspace: refused with the planner's reason, nothing moves.
        before = pose()
        el = driver.find_element(By.CSS_SELECTOR, '[data-testid="target-x"]')
        el.clear()
        el.send_keys("500000")
        driver.find_element(By.CSS_SELECTOR, '[data-testid="move-button"]').click()
        refused = wait_for("ACK_REJECTED", lambda: "ACK_REJECTED" in text("ack") and text("ack"),
                           20)
        reason = refused.split("ACK_REJECTED", 1)[1].strip(": ")
        assert len(reason) > 10, f"no reason in {refused!r}"
        log(f"refused move: {refused}")
        time.sleep(0.5)
        after = pose()
        assert max(abs(a - b) for a, b in zip(before, after)) < 2.0, (before, after)
        assert text("state") == "HEXAPOD_ENABLED_IDLE", text("state")

        # The lag behind DDS: 5 s of streaming with no other request to the page (every frame
        # shown in that window), and everything shown so far (requests from this script, e.g.
        # a screenshot, stall the page's renderer too).
        n0 = len(stats()["lags"])
        p0 = stats()["parts"][-1]["arrived"]
        time.sleep(5)
        s = stats()
        window = s["lags"][n0:]
        lags = s["lags"]
        js = s["jsMs"]
        figures.update({"window_frames_per_s": round(len(window) / 5, 1),
                   "lag_p50_ms": round(percentile(window, 50), 2),
                   "lag_p99_ms": round(percentile(window, 99), 2),
                   "lag_max_ms": round(max(window), 2),
                   **lag_parts([p for p in s["parts"] if p["arrived"] > p0 and p["shown"]]),
                   "all_frames": len(lags), "all_lag_p50_ms": round(percentile(lags, 50), 2),
                   "all_lag_max_ms": round(max(lags), 2),
                   "js_per_frame_p50_ms": round(percentile(js, 50), 2),
                   "js_per_frame_max_ms": round(max(js), 2),
                   "chart_redraw_p50_ms": round(percentile(s["chartMs"], 50), 2),
                   "renderer": s["renderer"]})
        shot = os.path.join(args.out, "console.png")
        driver.save_screenshot(shot)
        log(f"screenshot {shot}")
        check_console()

        # The recording browser: the recorder's file, the estimate's x over time, drawn. The
        # move took the pivot's x from 0 to 60 um (the platform origin's, plotted, ~50 um: the
        # move's 4 and 12 arcsec turn about the pivot): the plotted values span 30 um at least.
        driver.find_element(By.CSS_SELECTOR, '[data-testid="recordings-refresh"]').click()
        wait_for("the recording's topics", lambda: driver.execute_script(
            "return [...document.querySelector('[data-testid=\"recording-topic\"]').options]"
            ".some((o) => o.value === 'hexapod/PlatformState')"), 20)
        driver.execute_script(
            "const t = document.querySelector('[data-testid=\"recording-topic\"]');"
            "t.value = 'hexapod/PlatformState'; t.dispatchEvent(new Event('change'));")
        field = wait_for("PlatformState's fields", lambda: driver.execute_script(
            "const o = [...document.querySelector('[data-testid=\"recording-field\"]').options]"
            ".find((o) => /position_m\\[0\\]$/.test(o.value)); return o ? o.value : null;"), 20)
        driver.execute_script(
            "document.querySelector('[data-testid=\"recording-field\"]').value = arguments[0];",
            field)
        driver.find_element(By.CSS_SELECTOR, '[data-testid="recording-plot-button"]').click()
        plot = wait_for("the plot", lambda: stats().get("recordingPlot"), 30)
        status = text("recording-status")
        log(f"recording browser: {field}: {status}")
        assert plot["points"] >= 100 and plot["unit"] == "m", plot
        assert plot["max"] - plot["min"] > 30e-6, f"x does not show the move: {plot}"
        assert driver.execute_script(
            "return !!(window.Chart && Chart.getChart(document.querySelector("
            "'[data-testid=\"recording-plot\"]')))"), "no chart on the recording canvas"
        driver.execute_script("document.querySelector('[data-testid=\"recording-plot\"]')"
                              ".scrollIntoView()")
        driver.save_screenshot(os.path.join(args.out, "recording.png"))
        # A file that is not there, or outside the folder: 400 with the reason (from here: the
        # page would log the failed request as an error).
        for q, why in (("file=nope.hxr&topic=x&field=y", "no recording"),
                       ("file=..%2Fconsole.url&topic=x&field=y", "not a name under")):
            try:
                urllib.request.urlopen(f"{url.split('?')[0]}api/recording/series?{q}", timeout=10)
                raise AssertionError(f"{q}: answered 200")
            except urllib.error.HTTPError as e:
                body = e.read().decode()
                assert e.code == 400 and why in body, (q, e.code, body)
        check_console()

        # Without the token: read-only, and says so; a command is refused by the console.
        driver.get(url.split("?")[0])
        wait_for("read-only", lambda: "read-only" in text("mode"), 10)
        assert not driver.find_element(By.CSS_SELECTOR,
                                       '[data-testid="move-button"]').is_enabled()
        driver.execute_script("send('home')")
        wait_for("REFUSED", lambda: "REFUSED" in text("ack"), 10)
        check_console()
        assert not errors, f"JavaScript console errors: {errors}"
        log("all checks passed")
        return 0
    finally:
        if driver is not None:
            driver.quit()
        if rec is not None:
            interrupt(rec, 20)
        interrupt(run, 30)
        run_out.close()
        if figures:
            # The machine's floor next to the figures: hexapod-run's timer probe (1 ms periods,
            # normal priority, the second before the start), from its summary.
            with open(os.path.join(args.out, "hexapod-run.out")) as f:
                m = re.search(r"machine floor: +([0-9.]+) % of 1 ms timer periods missed, wake "
                              r"p50 ([0-9.]+) us, p99 ([0-9.]+) us, max ([0-9.]+) us", f.read())
            if m:
                figures.update({"floor_missed_percent": float(m.group(1)),
                                "floor_wake_p50_us": float(m.group(2)),
                                "floor_wake_p99_us": float(m.group(3)),
                                "floor_wake_max_us": float(m.group(4))})
            log(json.dumps(figures))


if __name__ == "__main__":
    try:
        sys.exit(main())
    except AssertionError as e:
        log(f"FAILED: {e}")
        sys.exit(1)
