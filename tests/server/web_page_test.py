#!/usr/bin/env python3
"""The web page in a real browser (headless Chromium through Selenium):
starts `tessera serve`, submits jobs through the form, waits for their rows
to finish with a loaded thumbnail, sees an API error shown, cancels jobs
from the list, opens a job's page (stats and image), and checks that the
page asked for nothing but the server itself. Saves a screenshot of the job
list (1200x800) to --screenshot PATH, else to $TESSERA_WEB_SCREENSHOT if set.

A missing browser, driver or Selenium is a failure, not a skip: the test
packages (tools/bootstrap.sh) include chromium, chromium-driver and
python3-selenium.

usage: web_page_test.py TESSERA_BINARY SOURCE_DIR [--screenshot PATH]"""
import argparse
import json
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import urllib.parse

WAIT_S = 60  # the longest any one step may take
NETWORK_SCHEMES = {"http", "https", "ws", "wss", "ftp"}
MAX_PIXELS = 512 * 512  # the server's limit: a bigger job is an error only the server can report


# What the page shows and logs, printed with a failure once a page is open.
diagnose = None


def fail(msg):
    print(f"web_page_test: FAIL: {msg}", file=sys.stderr)
    if diagnose:
        try:
            print(diagnose(), file=sys.stderr)
        except Exception as e:  # the browser itself may be gone
            print(f"(no diagnostics: {e})", file=sys.stderr)
    sys.exit(1)


try:
    from selenium import webdriver
    from selenium.common.exceptions import TimeoutException, WebDriverException
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import Select, WebDriverWait
except ImportError as e:
    fail(f"Selenium is not importable by {sys.executable} ({e}): install python3-selenium")


def start_server(binary, source_dir, data_dir):
    """`tessera serve` on a free loopback port; returns (process, base URL)."""
    cmd = [binary, "serve", "--host", "127.0.0.1", "--port", "0", "--scenes", str(source_dir / "scenes"),
           "--max-pixels", str(MAX_PIXELS), "--data-dir", str(data_dir)]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True)
    deadline = time.monotonic() + WAIT_S
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        if not line:
            fail(f"tessera serve exited ({proc.wait()}) before listening")
        m = re.search(r"listening on (http://\S+)", line)
        if m:
            # Drained from here on, so the server never blocks on a full pipe.
            threading.Thread(target=proc.stdout.read, daemon=True).start()
            return proc, m.group(1).rstrip("/")
    fail("tessera serve printed no 'listening on' line")


def start_browser(profile_dir):
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    driver = shutil.which("chromedriver") or ("/usr/bin/chromedriver" if os.path.exists("/usr/bin/chromedriver") else None)
    if not chromium or not driver:
        fail(f"no Chromium ({chromium}) or ChromeDriver ({driver}): install chromium and chromium-driver")
    opts = webdriver.ChromeOptions()
    opts.binary_location = chromium
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1200,800",
              "--no-first-run", "--disable-extensions", "--disable-background-networking",
              "--disable-component-update", "--disable-sync", f"--user-data-dir={profile_dir}"):
        opts.add_argument(a)
    # Every request the page makes, from the DevTools network events.
    opts.set_capability("goog:loggingPrefs", {"performance": "ALL", "browser": "ALL"})
    try:
        return webdriver.Chrome(service=Service(executable_path=driver), options=opts)
    except WebDriverException as e:
        fail(f"cannot start Chromium through {driver}: {e.msg}")


class Page:
    def __init__(self, browser, base):
        self.b = browser
        self.base = base
        self.requested = set()

    def wait(self, what, cond, timeout=WAIT_S):
        try:
            return WebDriverWait(self.b, timeout, poll_frequency=0.1).until(lambda _: cond())
        except TimeoutException:
            fail(f"timed out after {timeout} s waiting for {what}")

    def js(self, script, *args):
        return self.b.execute_script(script, *args)

    def find(self, css):
        return self.b.find_element(By.CSS_SELECTOR, css)

    def row_value(self, job_id, css):
        return self.js(
            "const r = document.querySelector(`tr[data-job-id='${arguments[0]}']`);"
            "const e = r && r.querySelector(arguments[1]); return e ? e.textContent : null;", job_id, css)

    def submit(self, width, height, spp, **more):
        """Submits the form; returns the new job's id."""
        before = self.last_job()
        self.fill_and_send(width, height, spp, **more)
        return self.wait("the submitted job's id", lambda: (lambda j: j if j and j != before else None)(self.last_job()))

    def last_job(self):
        return self.js("return document.querySelector('#submit-form').dataset.lastJob || null;")

    def fill_and_send(self, width, height, spp, **more):
        for field, value in (("width", width), ("height", height), ("spp-x", spp[0]), ("spp-y", spp[1])):
            box = self.find(f"input#{field}")
            box.clear()
            box.send_keys(str(value))
        extra = self.find("textarea#config-extra")
        extra.clear()
        if more:
            extra.send_keys(json.dumps(more))
        self.find("button#submit").click()

    def wait_state(self, job_id, states, timeout=WAIT_S):
        return self.wait(f"job {job_id} to reach {states}",
                         lambda: (lambda s: s if s in states else None)(self.row_value(job_id, "td.state")), timeout)

    def collect_requests(self):
        """Every URL the page's documents asked for, and every network URL
        the browser asked for (its own start page's chrome:// files aside)."""
        for entry in self.b.get_log("performance"):
            msg = json.loads(entry["message"])["message"]
            if msg.get("method") == "Network.requestWillBeSent":
                url = msg["params"]["request"]["url"]
                scheme = urllib.parse.urlsplit(url).scheme
                if msg["params"].get("documentURL", "").startswith(self.base) or scheme in NETWORK_SCHEMES:
                    self.requested.add(url)
        self.requested.update(self.js("return performance.getEntriesByType('resource').map(e => e.name);"))


def check_page(page, screenshot):
    global diagnose
    b = page.b
    # The viewport itself 1200x800, whatever the window's decorations take.
    b.execute_cdp_cmd("Emulation.setDeviceMetricsOverride", {"width": 1200, "height": 800, "deviceScaleFactor": 1, "mobile": False})

    def shown():
        box = page.js("const e = document.querySelector('#error'); return e.hidden ? null : e.textContent.trim();")
        logs = [e["message"] for e in b.get_log("browser")]
        return f"page {b.current_url}\nerror shown: {box!r}\nbrowser log: {logs}"
    diagnose = shown
    b.get(page.base + "/")
    page.wait("the scene list", lambda: page.js("return document.querySelector('#scene').dataset.loaded === 'true';"))
    scenes = [o.get_attribute("value") for o in Select(page.find("select#scene")).options]
    if "cornell-bunny" not in scenes:
        fail(f"select#scene lacks cornell-bunny: {scenes}")
    Select(page.find("select#scene")).select_by_value("cornell-bunny")

    # A small job from the form, to done, with its thumbnail loaded.
    first = page.submit(32, 32, (1, 1))
    page.wait_state(first, {"done"})
    page.wait("the first job's thumbnail to load", lambda: page.js(
        "const i = document.querySelector(`tr[data-job-id='${arguments[0]}'] img.thumb`);"
        "return i && !i.hidden && i.complete && i.naturalWidth === 32;", first))
    if page.row_value(first, ".progress .pct") != "100%":
        fail(f"progress of a done job shows {page.row_value(first, '.progress .pct')!r}")

    # An API error: the server's message is shown to the user.
    page.fill_and_send(1024, 1024, (1, 1))
    page.wait("the error message", lambda: page.find("#error").is_displayed())
    msg = page.find("#error-message").text
    if "--max-pixels" not in msg:
        fail(f"the error shown is not the server's pixel limit: {msg!r}")
    page.find("button#error-dismiss").click()

    # A second small job, then a long one (running) and one behind it (queued).
    second = page.submit(64, 48, (2, 2), max_depth=4)
    page.wait_state(second, {"done"})
    cells = [page.row_value(second, c) for c in ("td.scene", "td.size", "td.spp", "td.priority .value")]
    if cells != ["cornell-bunny", "64×48", "4", "0"]:
        fail(f"the second job's scene, size, samples and priority cells show {cells}")
    long_job = page.submit(256, 256, (16, 16), tile_size=8, tile_order="spiral")  # tens of seconds: still running when cancelled
    queued = page.submit(128, 128, (4, 4))
    page.wait_state(long_job, {"running"})
    page.wait_state(queued, {"queued"})
    page.wait("the long job's progress", lambda: float(page.js(
        "return document.querySelector(`tr[data-job-id='${arguments[0]}'] .progress`).dataset.value;", long_job)) > 0.06)
    rows = page.js("return [...document.querySelectorAll('#jobs tbody tr')].map(r => r.dataset.jobId);")
    if rows[:4] != [queued, long_job, second, first]:
        fail(f"rows are not newest first: {rows}")
    if screenshot:
        screenshot.parent.mkdir(parents=True, exist_ok=True)
        if not b.save_screenshot(str(screenshot)):
            fail(f"cannot write the screenshot {screenshot}")
        print(f"web_page_test: screenshot {screenshot}")

    # Re-prioritised from the list (PATCH), while queued.
    page.find(f"tr[data-job-id='{queued}'] button.prio-up").click()
    page.wait("the raised priority", lambda: page.row_value(queued, "td.priority .value") == "10")

    # The running job's page: its preview so far, progress through its event
    # stream; then cancelled from there.
    page.js("location.hash = arguments[0];", f"#/jobs/{long_job}")
    page.wait("the running job's page", lambda: page.find("#job-view").get_attribute("data-state") == "running")
    page.wait("the running job's preview", lambda: page.js(
        "const i = document.querySelector('#job-image'); return i.complete && i.naturalWidth === 256 && "
        "i.getAttribute('src').includes('/preview.png');"))
    progress = "return Number(document.querySelector('#job-summary .progress').dataset.value);"
    start = page.js(progress)
    page.wait("progress on the job page", lambda: page.js(progress) > start)
    page.collect_requests()
    if f"{page.base}/v1/jobs/{long_job}/events" not in page.requested:
        fail("the running job's page did not follow its event stream")
    page.find("button#job-cancel").click()
    page.wait("the job page to say cancelled", lambda: page.find("#job-view").get_attribute("data-state") == "cancelled")
    page.find("a#back").click()
    page.wait_state(long_job, {"cancelled"})

    # Cancel from the list.
    page.find(f"tr[data-job-id='{queued}'] button.cancel").click()
    page.wait_state(queued, {"cancelled"})

    # The job page: summary, stats, image.
    page.find(f"tr[data-job-id='{first}'] td.id a").click()
    page.wait("the job page", lambda: page.find("#job-view").is_displayed() and not page.find("#list-view").is_displayed())
    if not b.current_url.endswith(f"#/jobs/{first}"):
        fail(f"the job page's URL is {b.current_url}")
    page.wait("the stats", lambda: page.js("return document.querySelector('#job-stats').dataset.ready === 'true';"))
    stats = json.loads(page.find("#job-stats").text)
    if stats.get("config", {}).get("width") != 32 or stats.get("samples_per_pixel") != 1:
        fail(f"the stats shown are not the job's: {json.dumps(stats)[:300]}")
    page.wait("the job's image", lambda: page.js(
        "const i = document.querySelector('#job-image'); return i.complete && i.naturalWidth === 32 && "
        "i.getAttribute('src').endsWith('/image.png');"))
    if "done" not in page.find("#job-summary").text:
        fail(f"the summary does not say done: {page.find('#job-summary').text!r}")
    if "Mrays/s" not in page.find("#job-headline").text:
        fail(f"no headline figures: {page.find('#job-headline').text!r}")
    # Back to the list through the link.
    page.find("a#back").click()
    page.wait("the list again", lambda: page.find("#list-view").is_displayed())

    # Nothing asked of any host but the server.
    page.collect_requests()
    server_host = urllib.parse.urlsplit(page.base).netloc
    off = sorted(u for u in page.requested
                 if not u.startswith("data:") and urllib.parse.urlsplit(u).netloc != server_host)
    if off:
        fail(f"the page asked hosts other than {server_host}: {off}")
    if not any(u.endswith("/ui/app.js") for u in page.requested):
        fail(f"the request log saw no /ui/app.js: {sorted(page.requested)}")

    # No script error (failed loads, such as the deliberate 422, are expected).
    errors = [e["message"] for e in b.get_log("browser")
              if e["level"] == "SEVERE" and "Failed to load resource" not in e["message"]]
    if errors:
        fail(f"the page logged errors: {errors}")
    print(f"web_page_test: ok ({len(page.requested)} distinct requests, all to {server_host})")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("binary")
    ap.add_argument("source_dir", type=pathlib.Path)
    ap.add_argument("--screenshot", type=pathlib.Path, default=os.environ.get("TESSERA_WEB_SCREENSHOT") or None)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="tessera-web-") as tmp:
        tmp = pathlib.Path(tmp)
        server, base = start_server(args.binary, args.source_dir, tmp / "data")
        browser = None
        try:
            browser = start_browser(tmp / "profile")
            check_page(Page(browser, base), pathlib.Path(args.screenshot) if args.screenshot else None)
        finally:
            if browser:
                browser.quit()
            server.terminate()
            try:
                server.wait(timeout=20)
            except subprocess.TimeoutExpired:
                server.kill()
                fail("tessera serve did not stop within 20 s of SIGTERM")


if __name__ == "__main__":
    main()
