#!/usr/bin/python3
"""report_html.py makes a page that headless Chromium shows with every image decoded; a figure
that is missing stops it (no page with a broken image is written); the Chromium probe itself
sees a broken image when there is one. Run by ctest (compare-report-page-in-chromium)."""

import os
import shutil
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
PAGE = os.path.join(ROOT, "compare", "plots", "report_html.py")
CHECK = os.path.join(HERE, "check_html.py")

REPORT = """# mesowall verification report

Command: `mesowall verify --quick` with 2 threads; models took 60.1 s wall.

Contents: [goals](#goals) · [decomposition](#error-decomposition-spec-43)

- goals met: **1 of 2**

## Goals

| case | quantity | error | pass |
|---|---|---|---|
| tube_x | lambda_z | 0.1 % | pass |
| sheet_y | lambda_x | 9 % | **FAIL** |

## Error decomposition (SPEC §4.3)

```
level  particles  error
0      520        1.0e-2
```

## Figures

### tube_x

![figure](tube_x/figure.png)

![walls](tube_x/walls.png)

### sheet_y

![difference](sheet_y/difference.svg)
"""


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    sys.stdout.write(r.stdout)
    sys.stderr.write(r.stderr)
    return r.returncode


def main():
    failures = []
    d = tempfile.mkdtemp(prefix="mesowall-report-page-")
    try:
        for case, name in (("tube_x", "figure.png"), ("tube_x", "walls.png"),
                           ("sheet_y", "difference.svg")):
            os.makedirs(os.path.join(d, case), exist_ok=True)
            fig, ax = plt.subplots(figsize=(3, 2))
            ax.plot([0, 1, 2], [0, 1, 4])
            fig.savefig(os.path.join(d, case, name))
            plt.close(fig)
        with open(os.path.join(d, "report.md"), "w") as f:
            f.write(REPORT)
        # 1. The page: written, self-contained (no file reference), every image decodes.
        if run([sys.executable, PAGE, d]) != 0:
            failures.append("report_html.py failed on a complete report")
        page = os.path.join(d, "report.html")
        text = open(page).read() if os.path.isfile(page) else ""
        if text.count("<img") != 3 or text.count('src="data:image/') != 3:
            failures.append("the page does not embed the 3 figures")
        for needle in ("<table>", "<pre>", "<strong>FAIL</strong>", 'id="goals"'):
            if needle not in text:
                failures.append(f"the page lacks {needle}")
        moved = os.path.join(d, "elsewhere.html")  # self-contained: shows anywhere
        if os.path.isfile(page):
            shutil.move(page, moved)
            if run([sys.executable, CHECK, moved]) != 0:
                failures.append("chromium shows a broken image in the page")
        # 2. A missing figure stops the page.
        os.remove(os.path.join(d, "tube_x", "walls.png"))
        if run([sys.executable, PAGE, d]) == 0 or os.path.isfile(page):
            failures.append("report_html.py wrote a page with a missing figure")
        # 3. The probe can fail: a page with a broken image.
        broken = os.path.join(d, "broken.html")
        with open(broken, "w") as f:
            f.write('<!DOCTYPE html><html><body><img src="no-such.png" alt="gone">'
                    '<img src="tube_x/figure.png" alt="ok"></body></html>')
        if run([sys.executable, CHECK, broken, "--expect-broken", "1"]) != 0:
            failures.append("check_html.py did not count exactly one broken image")
    finally:
        shutil.rmtree(d, ignore_errors=True)
    for f in failures:
        print("FAIL: " + f, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
