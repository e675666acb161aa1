"""The web view end to end (issue 8), over real processes and DDS on this machine:
- live: a browser (headless Chromium through Debian's chromedriver and Selenium) opens the page
  before a 25-agent RB run starts, sees the coverage shown rise, draws one marker per live agent,
  and a screenshot is kept; an SSE client gets states and then the end, and the stream closes;
- a stalled client (connected, never reading) does not slow the lockstep: steps/s with and without
  it are printed, and the run with it is not much slower;
- replay: the browser scrubs the recorded run to its end and shows the coverage of metrics.json;
- hardware in the loop: a replay whose header names a real vehicle draws it apart (class "real")
  and lists it in the "Real vehicles" panel, with the reason metrics.json gives for its leaving.
Screenshots go to BUILD/test-output/web_view/."""
import gzip
import json
import os
import re
import signal
import socket
import subprocess
import tempfile
import threading
import time
import unittest
import urllib.request
from pathlib import Path

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys

BUILD = Path(os.environ.get("SWARMSWEEP_BUILD_DIR", Path(__file__).resolve().parents[2] / "build"))
OUT = BUILD / "test-output" / "web_view"
AGENTS = 25


def binary(name):
    return str({"worldsim": BUILD / "worldsim/worldsim", "agent": BUILD / "agent/agent",
                "monitor": BUILD / "monitor/monitor", "inproc_run": BUILD / "worldsim/inproc_run"}[name])


class Run:
    """One lockstep RB run over DDS: the world and AGENTS agent processes, started on demand."""

    def __init__(self, domain, folder):
        self.domain, self.folder, self.procs = domain, Path(folder), []
        (self.folder / "logs").mkdir(parents=True, exist_ok=True)

    def start_monitor(self, *extra):
        self.monitor = subprocess.Popen(
            [binary("monitor"), "--domain", str(self.domain), "--out", str(self.folder), "--no-plots",
             "--timeout-s", "120", "--log-file", str(self.folder / "logs/monitor.log"), *extra],
            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        return self.monitor

    def url(self):
        """The monitor's first line names the page."""
        line = self.monitor.stdout.readline()
        match = re.match(r"web view: (http://\S+)", line)
        if not match:
            raise AssertionError(f"no web view URL from the monitor: {line!r}")
        return match.group(1)

    def start_swarm(self):
        common = ["--approach", "rb", "--seed", "1", "--domain", str(self.domain)]
        log = lambda name: ["--log-file", str(self.folder / "logs" / f"{name}.log")]
        self.procs.append(subprocess.Popen([binary("worldsim"), *common, *log("worldsim")],
                                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        for i in range(AGENTS):
            self.procs.append(subprocess.Popen([binary("agent"), "--id", str(i), *common, *log(f"agent_{i:02d}")],
                                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))

    def finish(self, timeout=120):
        out, _ = self.monitor.communicate(timeout=timeout)
        for p in self.procs:
            try:
                p.wait(timeout=15)
            except subprocess.TimeoutExpired:
                p.kill()
        return self.monitor.returncode, out

    def stop(self):
        for p in [*self.procs, getattr(self, "monitor", None)]:
            if p and p.poll() is None:
                p.kill()
                p.wait()
        if getattr(self, "monitor", None) and self.monitor.stdout:
            self.monitor.stdout.close()

    def metrics(self):
        return json.loads((self.folder / "metrics.json").read_text())


def varint(b, i):
    v = s = 0
    while True:
        c = b[i]
        i += 1
        v |= (c & 0x7F) << s
        s += 7
        if c < 0x80:
            return v, i


def encode_varint(v):
    out = bytearray()
    while v >= 0x80:
        out.append(v & 0x7F | 0x80)
        v >>= 7
    out.append(v)
    return bytes(out)


def name_real_vehicles(recording, ids):
    """Rewrites a recording's header (docs/RECORDING.md) as a hardware-in-the-loop run's would be."""
    b = gzip.open(recording).read()
    assert b[:7] == b"SWREC1\n"
    n, i = varint(b, 7)
    header = json.loads(b[i:i + n])
    header["real_vehicles"] = ids
    text = json.dumps(header).encode()
    with gzip.open(recording, "wb") as out:
        out.write(b[:7] + encode_varint(len(text)) + text + b[i + n:])


def browser():
    options = webdriver.ChromeOptions()
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1400,900"):
        options.add_argument(a)
    options.binary_location = "/usr/bin/chromium"
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)


def wait_until(predicate, timeout, what):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


def read_events(url, sink):
    """Reads the SSE stream to its end, appending (event, data) pairs to sink; sink.closed at EOF."""
    with urllib.request.urlopen(url + "events", timeout=60) as stream:
        kind = None
        for raw in stream:
            line = raw.decode().rstrip("\n")
            if line.startswith("event: "):
                kind = line[7:]
            elif line.startswith("data: "):
                sink.append((kind, json.loads(line[6:])))
    sink.closed = True


class Events(list):
    closed = False


class WebView(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        OUT.mkdir(parents=True, exist_ok=True)
        cls.tmp = Path(tempfile.mkdtemp(prefix="web-view-"))

    def test_1_live_page_and_replay(self):
        run = Run(186, self.tmp / "live")
        driver = None
        try:
            run.start_monitor("--http", "0", "--http-host", "127.0.0.1", "--http-linger-s", "3")
            url = run.url()
            driver = browser()
            driver.get(url)
            events = Events()
            reader = threading.Thread(target=read_events, args=(url, events), daemon=True)
            reader.start()
            run.start_swarm()
            # The page has the run's setup and shows coverage rising while the run goes on.
            shown_value = lambda: float(driver.find_element(By.ID, "covered").get_attribute("data-value"))
            wait_until(lambda: shown_value() > 0, 90, "the coverage shown to rise above 0")
            first = shown_value()
            shown = wait_until(lambda: driver.execute_script(
                "const c = Number(document.getElementById('covered').dataset.value);"
                "return c > 0.02 ? [c, document.querySelectorAll('#uavs .uav').length,"
                " document.getElementById('live').textContent, document.getElementById('mode').textContent] : null"),
                60, "the coverage shown to pass 2 %")
            driver.save_screenshot(str(OUT / "live.png"))
            covered, markers, live_text, mode = shown
            self.assertEqual(mode, "live")
            self.assertEqual(markers, int(live_text.split("/")[0]), f"markers {markers}, live agents {live_text}")
            self.assertEqual(markers, AGENTS)
            rc, out = run.finish()
            self.assertEqual(rc, 0, out)
            metrics = run.metrics()
            self.assertTrue(metrics["completed"])
            wait_until(lambda: driver.find_element(By.ID, "mode").text == "FINISHED", 10, "the page to show the end")
            driver.save_screenshot(str(OUT / "live_finished.png"))
            # The event stream: states, then the end with the run's metrics, then EOF.
            reader.join(timeout=10)
            self.assertTrue(events.closed, "the event stream did not end with the run")
            kinds = [k for k, _ in events]
            self.assertIn("setup", kinds)
            steps = [d["step"] for k, d in events if k == "state"]
            self.assertGreater(len(steps), 3)
            self.assertEqual(steps, sorted(steps))
            self.assertEqual(kinds[-1], "end")
            self.assertEqual(events[-1][1]["cct_steps"], metrics["cct_steps"])
            print(f"live: {len(steps)} states streamed over {metrics['timing']['wall_s']:.1f} s of run; "
                  f"coverage first shown {100 * first:.1f} %")
            size = (run.folder / "recording.bin.gz").stat().st_size
            print(f"recording: {size} bytes for {metrics['steps'] + metrics['setup_steps']} steps x {AGENTS} UAVs")

            # Replay of the same run folder: scrub to the end, the coverage shown is metrics.json's.
            replay = subprocess.Popen([binary("monitor"), "--replay", str(run.folder), "--http", "0",
                                       "--http-host", "127.0.0.1", "--replay-speed", "1"],
                                      stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
            try:
                line = replay.stdout.readline()
                replay_url = re.match(r"web view: (http://\S+)", line).group(1)
                driver.get(replay_url)
                timeline = wait_until(lambda: driver.find_element(By.ID, "timeline").get_attribute("max") != "0" and
                                      driver.find_element(By.ID, "timeline"), 20, "the replay's timeline")
                self.assertEqual(driver.find_element(By.ID, "mode").text, "REPLAY")
                timeline.send_keys(Keys.END)  # scrub to the end, as a user would
                last = timeline.get_attribute("max")
                wait_until(lambda: driver.find_element(By.ID, "step").text == last, 20, "the replay to reach the end")
                shown_covered = float(driver.find_element(By.ID, "covered").get_attribute("data-value"))
                driver.save_screenshot(str(OUT / "replay_end.png"))
                self.assertEqual(shown_covered, metrics["covered_fraction"])
                self.assertEqual(float(driver.find_element(By.ID, "metrics").get_attribute("data-covered")),
                                 metrics["covered_fraction"])
            finally:
                replay.send_signal(signal.SIGINT)
                self.assertEqual(replay.wait(timeout=10), 0)
                replay.stdout.close()
        finally:
            if driver:
                driver.quit()
            run.stop()

    def test_2_a_stalled_client_does_not_slow_the_lockstep(self):
        rates = {}
        for name in ("without", "stalled"):
            run = Run(187, self.tmp / name)
            stalled = None
            try:
                if name == "stalled":
                    run.start_monitor("--http", "0", "--http-host", "127.0.0.1", "--http-linger-s", "0")
                    port = int(run.url().rsplit(":", 1)[1].strip("/"))
                    stalled = socket.socket()
                    stalled.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
                    stalled.connect(("127.0.0.1", port))
                    stalled.sendall(b"GET /events HTTP/1.1\r\nHost: x\r\n\r\n")  # and never read
                else:
                    run.start_monitor()
                run.start_swarm()
                started = time.monotonic()
                rc, out = run.finish()
                self.assertEqual(rc, 0, out)
                self.assertTrue(run.metrics()["completed"])
                rates[name] = run.metrics()["timing"]["steps_per_s"]
                print(f"{name} a stalled client: {rates[name]:.0f} steps/s; monitor done "
                      f"{time.monotonic() - started:.1f} s after the swarm started")
            finally:
                if stalled:
                    stalled.close()
                run.stop()
        # A loose bound: the monitor is another process, fed by best-effort topics; only a stall
        # that reached the world would halve its rate.
        self.assertGreater(rates["stalled"], 0.5 * rates["without"], rates)

    def test_3_a_real_vehicle_is_drawn_apart_and_listed(self):
        folder = self.tmp / "hil"
        subprocess.run([binary("inproc_run"), "--approach", "rb", "--seed", "1", "--out", str(folder), "--quiet",
                        "--no-plots"], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=60)
        name_real_vehicles(folder / "recording.bin.gz", [2])
        metrics = json.loads((folder / "metrics.json").read_text())
        metrics["hil"] = {"vehicles": [{"id": 2, "left": {"step": 40, "reason": "telemetry lost"}}]}
        (folder / "metrics.json").write_text(json.dumps(metrics))
        replay = subprocess.Popen([binary("monitor"), "--replay", str(folder), "--http", "0", "--http-host", "127.0.0.1"],
                                  stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        driver = None
        try:
            url = re.match(r"web view: (http://\S+)", replay.stdout.readline()).group(1)
            driver = browser()
            driver.get(url)
            shown = wait_until(lambda: driver.execute_script(
                "const real = [...document.querySelectorAll('#uavs .uav.real')];"
                "const rows = [...document.querySelectorAll('#real tbody tr')];"
                "return real.length && rows.length ? [real.map((g) => g.dataset.id), real[0].textContent,"
                " document.querySelectorAll('#uavs .uav').length, document.getElementById('real-panel').hidden,"
                " rows.map((r) => [...r.cells].map((c) => c.textContent))] : null"),
                20, "a real vehicle drawn and listed")
            driver.save_screenshot(str(OUT / "replay_real_vehicle.png"))
            real, label, markers, hidden, rows = shown
            self.assertEqual(real, ["2"])
            self.assertEqual(label, "2")
            self.assertEqual(markers, metrics["agents"])
            self.assertFalse(hidden)
            self.assertEqual(rows[0][0], "2")
            self.assertEqual(rows[0][1], "–", "a replay has no link ages")
            self.assertIn(rows[0][2], ("yes", "no"))
            self.assertEqual(rows[0][3], "telemetry lost")
        finally:
            if driver:
                driver.quit()
            replay.send_signal(signal.SIGINT)
            self.assertEqual(replay.wait(timeout=10), 0)
            replay.stdout.close()


if __name__ == "__main__":
    unittest.main()
