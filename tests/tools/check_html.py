#!/usr/bin/python3
"""Loads an HTML page in headless Chromium (Debian's chromium) and fails if any <img> did not
decode (naturalWidth 0), the page shows fewer images than its source holds, or an in-page link
(#anchor) has no target.

Usage: /usr/bin/python3 tests/tools/check_html.py PAGE.html [--expect-broken N]
The page itself is not changed: a copy beside it (same folder, so relative links resolve) gets a
probe script that, once the page has loaded, writes the number of images and of broken ones into
the DOM; Chromium's --dump-dom prints it. Exit 0 if the count of broken images is N (default 0).
"""

import os
import re
import shutil
import subprocess
import sys
import tempfile

PROBE = """<script>
window.addEventListener('load', function () {
  var imgs = Array.prototype.slice.call(document.images);
  var broken = imgs.filter(function (i) { return !i.complete || i.naturalWidth === 0; });
  var p = document.createElement('pre');
  p.id = 'mesowall-probe';
  var links = Array.prototype.slice.call(document.querySelectorAll('a[href^="#"]'));
  var dead = links.filter(function (a) {
    return !document.getElementById(decodeURIComponent(a.getAttribute('href').slice(1)));
  });
  p.textContent = 'anchors=' + dead.length + ' images=' + imgs.length + ' broken=' +
    broken.length + ' names=' +
    broken.map(function (i) { return i.alt || i.getAttribute('src').slice(0, 80); }).join('|');
  document.body.appendChild(p);
});
</script>
"""


def chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        p = shutil.which(name)
        if p:
            return p
    return None


def main(argv):
    args = [a for a in argv[1:]]
    expect = 0
    if "--expect-broken" in args:
        k = args.index("--expect-broken")
        expect = int(args[k + 1])
        del args[k:k + 2]
    if len(args) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    page = os.path.abspath(args[0])
    browser = chromium()
    if browser is None:
        print("check_html: no chromium (apt-get install chromium)", file=sys.stderr)
        return 1
    with open(page, encoding="utf-8") as f:
        text = f.read()
    n_source = len(re.findall(r"<img\b", text))
    probed = text.replace("</body>", PROBE + "</body>") if "</body>" in text else text + PROBE
    copy = os.path.join(os.path.dirname(page), ".probe-" + os.path.basename(page))
    profile = tempfile.mkdtemp(prefix="mesowall-chromium-")
    try:
        with open(copy, "w", encoding="utf-8") as f:
            f.write(probed)
        cmd = [browser, "--headless", "--no-sandbox", "--disable-gpu",
               "--disable-background-networking", "--disable-component-update", "--disable-sync",
               "--no-first-run", "--allow-file-access-from-files", f"--user-data-dir={profile}",
               "--virtual-time-budget=10000", "--dump-dom", "file://" + copy]
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    finally:
        if os.path.exists(copy):
            os.remove(copy)
        shutil.rmtree(profile, ignore_errors=True)
    m = re.search(r"anchors=(\d+) images=(\d+) broken=(\d+) names=([^<]*)", r.stdout)
    if not m:
        print(f"check_html: {page}: the probe did not run (chromium exit {r.returncode}): "
              f"{r.stderr[-500:]}", file=sys.stderr)
        return 1
    n_dead, n_img, n_broken, names = int(m.group(1)), int(m.group(2)), int(m.group(3)), m.group(4)
    if n_dead:
        print(f"check_html: {page}: {n_dead} links to anchors that do not exist", file=sys.stderr)
        return 1
    print(f"check_html: {page}: {n_img} images, {n_broken} broken"
          + (f" ({names})" if n_broken else ""))
    if n_img != n_source:
        print(f"check_html: {page}: the source holds {n_source} <img>, the page {n_img}",
              file=sys.stderr)
        return 1
    return 0 if n_broken == expect else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
