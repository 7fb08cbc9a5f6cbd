"""Renders `dyad check --out DIR`'s report page (DIR/index.html) in headless Chromium and
checks it against the check's `--json` result: nothing the page asks for fails to load (it
must be self-contained), every image decodes, the page's text names every scenario, property
and counterexample of the result with its outcome, and the screenshot shows the outcome's
banner colour at the top and a drawn figure for every counterexample.

usage: html_check.py RESULT.json DIR/index.html SCREENSHOT.png

Needs playwright (PyPI; driving Debian's /usr/bin/chromium, no browser download) and Pillow.
"""

import json
import sys
from pathlib import Path

from PIL import Image
from playwright.sync_api import sync_playwright

# The banner colours of the page's style sheet (explore/src/html.rs), per outcome.
BANNER = {
    "holds": (0x1E, 0x84, 0x49),
    "violated": (0xC0, 0x39, 0x2B),
    "fault": (0xD3, 0x54, 0x00),
    "invalid": (0x7F, 0x8C, 0x8D),
}
FLAGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


def near(a, b, tol=6):
    return all(abs(x - y) <= tol for x, y in zip(a, b))


def main():
    result = json.loads(Path(sys.argv[1]).read_text())
    page_path = Path(sys.argv[2]).resolve()
    shot = sys.argv[3]
    problems = []
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path="/usr/bin/chromium", args=FLAGS)
        page = browser.new_page(viewport={"width": 1300, "height": 900})
        requests = []
        page.on("request", lambda r: requests.append(r.url))
        page.on("requestfailed", lambda r: problems.append(f"failed to load {r.url}: {r.failure}"))
        page.on("console", lambda m: m.type == "error" and problems.append(f"console error: {m.text}"))
        response = page.goto(page_path.as_uri(), wait_until="load")
        if response is None or not response.ok:
            problems.append(f"the page itself did not load: {response}")
        # Self-contained: the page may ask for nothing but itself and data: images.
        for url in requests:
            if url != page_path.as_uri() and not url.startswith("data:"):
                problems.append(f"the page asks for {url}")
        images = page.evaluate(
            "Array.from(document.images).map(i => [i.alt, i.complete, i.naturalWidth, i.naturalHeight])"
        )
        for alt, complete, w, h in images:
            if not complete or w == 0 or h == 0:
                problems.append(f"image `{alt}` did not decode ({w}×{h})")
        text = page.inner_text("body")
        title = page.inner_text("#outcome")
        if title.strip() != f"dyad check: {result['outcome']}":
            problems.append(f"banner says `{title}`, the result `{result['outcome']}`")
        figures = 0
        for s in result["scenarios"]:
            for needle in [s["scenario"], s["file"]] + [p["name"] for p in s["properties"]]:
                if needle not in text:
                    problems.append(f"the page does not name `{needle}`")
            for c in s["counterexamples"]:
                if f"Counterexample: {c['property']}" not in text:
                    problems.append(f"no counterexample section for `{c['property']}`")
                if c.get("trace"):
                    figures += 1
                    if f"dyad replay {c['trace']}" not in text:
                        problems.append(f"no replay command for {c['trace']}")
                for k, v in c["values"].items():
                    if k not in text or v not in text:
                        problems.append(f"shrunk value {k} = {v} not shown")
        if len(images) != figures:
            problems.append(f"{len(images)} figures for {figures} recorded counterexamples")
        page.screenshot(path=shot, full_page=True)
        # Where each figure is on the page, to look at its pixels.
        boxes = page.evaluate(
            "Array.from(document.images).map(i => { const r = i.getBoundingClientRect();"
            " return [r.left + scrollX, r.top + scrollY, r.width, r.height]; })"
        )
        browser.close()
    img = Image.open(shot).convert("RGB")
    want = BANNER[result["outcome"]]
    top = [img.getpixel((x, y)) for x in range(40, 600, 20) for y in range(25, 60, 5)]
    if sum(near(px, want) for px in top) < len(top) // 2:
        problems.append(f"the screenshot's banner is not {result['outcome']}'s colour {want}")
    for x, y, w, h in boxes:
        px = [img.getpixel((int(x + w * i / 40), int(y + h * j / 20))) for i in range(1, 40) for j in range(1, 20)]
        drawn = sum(1 for c in px if c != (255, 255, 255))
        if drawn < len(px) // 20:
            problems.append(f"a figure at ({x:.0f}, {y:.0f}) is blank in the screenshot ({drawn} of {len(px)} drawn)")
    for p_ in problems:
        print("html_check:", p_)
    print(f"{page_path}: {len(requests)} request(s), {len(images)} figure(s), {len(problems)} problem(s)")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
