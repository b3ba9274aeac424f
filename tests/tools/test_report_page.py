#!/usr/bin/python3
"""The page `mesowall verify` writes (report.html beside report.md, through report_html.py) shows
every image decoded in headless Chromium, the walls picture among them; a figure that is missing
stops the page (no page with a broken image is written); the Chromium probe itself sees a broken
image when there is one. Run by ctest (compare-report-page-in-chromium) as

    /usr/bin/python3 tests/tools/test_report_page.py MESOWALL_PROGRAM

on a cheap verify: one shipped case (the table-1 tube, alpha = 30 deg) with every model."""

import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
PAGE = os.path.join(ROOT, "compare", "plots", "report_html.py")
CHECK = os.path.join(HERE, "check_html.py")
CASE = "tube_a30_neo_hookean"


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    sys.stdout.write(r.stdout)
    sys.stderr.write(r.stderr)
    return r.returncode


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    failures = []
    d = tempfile.mkdtemp(prefix="mesowall-report-page-")
    try:
        cases, out = os.path.join(d, "cases"), os.path.join(d, "out")
        os.makedirs(cases)
        shutil.copy(os.path.join(ROOT, "cases", CASE + ".prm"), cases)
        # 1. The pipeline's page: written by verify, self-contained, every image decodes.
        if run([argv[1], "verify", "--quick", "--cases", cases, "--out", out]) != 0:
            failures.append("mesowall verify failed")
        page = os.path.join(out, "report.html")
        text = open(page).read() if os.path.isfile(page) else ""
        report = open(os.path.join(out, "report.md")).read() if text else ""
        n_figures = len(re.findall(r"!\[[^\]]*\]\(", report))
        if not text:
            failures.append("verify wrote no report.html")
        elif n_figures < 3 or text.count("<img") != n_figures \
                or text.count('src="data:image/') != n_figures:
            failures.append(f"the page does not embed the {n_figures} figures of report.md")
        for needle in ("<table>", 'alt="walls"', 'alt="figure"'):
            if text and needle not in text:
                failures.append(f"the page lacks {needle}")
        moved = os.path.join(d, "elsewhere.html")  # self-contained: shows anywhere
        if os.path.isfile(page):
            shutil.move(page, moved)
            if run([sys.executable, CHECK, moved]) != 0:
                failures.append("chromium shows a broken image in the page")
        # 2. A missing figure stops the page.
        walls = os.path.join(out, CASE, "walls.png")
        if os.path.isfile(walls):
            os.remove(walls)
            if run([sys.executable, PAGE, out]) == 0 or os.path.isfile(page):
                failures.append("report_html.py wrote a page with a missing figure")
        else:
            failures.append(f"verify rendered no {walls}")
        # 3. The probe can fail: a page with a broken image.
        broken = os.path.join(out, "broken.html")
        with open(broken, "w") as f:
            f.write('<!DOCTYPE html><html><body><img src="no-such.png" alt="gone">'
                    f'<img src="{CASE}/figure.png" alt="ok"></body></html>')
        if run([sys.executable, CHECK, broken, "--expect-broken", "1"]) != 0:
            failures.append("check_html.py did not count exactly one broken image")
    finally:
        shutil.rmtree(d, ignore_errors=True)
    for f in failures:
        print("FAIL: " + f, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
