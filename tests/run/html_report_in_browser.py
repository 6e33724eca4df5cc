#!/usr/bin/env python3
"""Opens a run's index.html in headless Chromium (Debian's chromium + chromium-driver, driven
over the W3C WebDriver protocol with the standard library only) and checks that every image
on the page loaded. Exit 0: all loaded; 1: an image is missing or broken (each named);
2: the browser could not be driven.

usage: html_report_in_browser.py RUN_DIR/index.html [--screenshot FILE.png]
"""
import base64
import json
import os
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request

CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"

# Waits for the page's load event, then loads every <img>'s source afresh and reports each
# that did not decode. Loaded afresh, not read off the page: the animation swaps its image's
# source every 100 ms, so on a loaded machine the page's own copy may be caught mid-load.
CHECK_IMAGES = """
const done = arguments[arguments.length - 1];
const probe = src => new Promise(resolve => {
  const im = new Image();
  im.onload = () => resolve(im.naturalWidth > 0);
  im.onerror = () => resolve(false);
  im.src = src;
});
const report = async () => {
  const srcs = Array.from(document.images).map(i => i.getAttribute('src'));
  const ok = await Promise.all(srcs.map(probe));
  done(srcs.map((src, k) => ({src: src, ok: ok[k]})));
};
if (document.readyState === 'complete') report(); else window.addEventListener('load', report);
"""


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def call(base, method, path, body=None):
    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(base + path, data=data, method=method,
                                 headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=60) as r:
        return json.load(r)["value"]


def main():
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    page = os.path.abspath(sys.argv[1])
    shot = sys.argv[sys.argv.index("--screenshot") + 1] if "--screenshot" in sys.argv else None
    if not os.path.isfile(page):
        print(f"no such page: {page}", file=sys.stderr)
        return 1
    for exe in (CHROMIUM, CHROMEDRIVER):
        if not os.access(exe, os.X_OK):
            print(f"{exe} is not installed (scripts/ensure_deps installs it)", file=sys.stderr)
            return 2
    port = free_port()
    driver = subprocess.Popen([CHROMEDRIVER, f"--port={port}", "--allowed-ips=127.0.0.1"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    base = f"http://127.0.0.1:{port}"
    profile = tempfile.mkdtemp(prefix="mapunc-chromium-")
    try:
        for _ in range(100):
            try:
                call(base, "GET", "/status")
                break
            except OSError:
                time.sleep(0.1)
        caps = {"capabilities": {"alwaysMatch": {"goog:chromeOptions": {
            "binary": CHROMIUM,
            "args": ["--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                     f"--user-data-dir={profile}", "--window-size=1400,2400"]}}}}
        session = call(base, "POST", "/session", caps)["sessionId"]
        try:
            call(base, "POST", f"/session/{session}/timeouts", {"script": 30000})
            call(base, "POST", f"/session/{session}/url", {"url": "file://" + page})
            images = call(base, "POST", f"/session/{session}/execute/async",
                          {"script": CHECK_IMAGES, "args": []})
            if shot:
                png = call(base, "GET", f"/session/{session}/screenshot")
                with open(shot, "wb") as f:
                    f.write(base64.b64decode(png))
        finally:
            call(base, "DELETE", f"/session/{session}")
    except OSError as e:
        print(f"cannot drive chromium: {e}", file=sys.stderr)
        return 2
    finally:
        driver.terminate()
        driver.wait(10)
        subprocess.run(["rm", "-rf", profile])
    broken = [i["src"] for i in images if not i["ok"]]
    print(f"{len(images)} images on the page, {len(broken)} missing or broken")
    for src in broken:
        print(f"  missing: {src}")
    return 0 if images and not broken else 1


if __name__ == "__main__":
    sys.exit(main())
