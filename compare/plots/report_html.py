#!/usr/bin/python3
"""The report as one page for a browser: DIR/report.html from DIR/report.md.

Usage: /usr/bin/python3 compare/plots/report_html.py DIR [--link]
Every figure the report names is embedded as a data URI (one self-contained file; --link keeps
relative links to the PNGs beside it instead). A figure that is missing or not a PNG/SVG/JPEG
stops the page with exit status 1 and the file's name (a page with a broken image is not
written). Headings get anchors and a contents list; tables, lists, code blocks, bold, inline
code and links are converted (the subset of Markdown that report.md uses). Prints the path.
"""

import base64
import html
import os
import re
import sys

MIME = {".png": "image/png", ".svg": "image/svg+xml", ".jpg": "image/jpeg", ".jpeg": "image/jpeg"}
MAGIC = {".png": b"\x89PNG\r\n\x1a\n", ".jpg": b"\xff\xd8", ".jpeg": b"\xff\xd8"}

CSS = """
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; margin: 0 auto; max-width: 1200px;
       padding: 1em 2em 4em; line-height: 1.45; color: #1a1a1a; background: #fff; }
h1 { border-bottom: 2px solid #345; padding-bottom: .3em; }
h2 { border-bottom: 1px solid #bbb; margin-top: 2em; padding-bottom: .2em; }
h3 { margin-top: 1.6em; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.9em; display: block;
        overflow-x: auto; }
th, td { border: 1px solid #ccc; padding: .25em .6em; text-align: left; white-space: nowrap; }
th { background: #eef2f6; }
tr:nth-child(even) td { background: #fafbfc; }
td.pass { color: #176b2c; } td.fail { color: #b00020; font-weight: bold; }
pre { background: #f5f6f8; padding: .8em; overflow-x: auto; font-size: 0.85em; }
code { background: #f0f1f3; padding: 0 .2em; }
figure { margin: 1em 0; }
figure img { max-width: 100%; height: auto; border: 1px solid #e3e3e3; }
figcaption { font-size: 0.85em; color: #555; }
nav { background: #f7f8fa; border: 1px solid #e0e0e0; padding: .5em 1.5em; font-size: 0.9em; }
nav ul { columns: 2; }
"""


class MissingFigure(Exception):
    pass


def inline(text, root, link):
    """Inline Markdown of one line: images are handled by the caller; code, bold, links."""
    parts = re.split(r"(`[^`]*`)", text)
    out = []
    for p in parts:
        if p.startswith("`") and p.endswith("`") and len(p) >= 2:
            out.append("<code>" + html.escape(p[1:-1]) + "</code>")
            continue
        s = html.escape(p, quote=False)
        s = re.sub(r"\*\*(.+?)\*\*", r"<strong>\1</strong>", s)
        s = re.sub(r"\[([^\]]+)\]\(([^)\s]+)\)",
                   lambda m: f'<a href="{html.escape(m.group(2))}">{m.group(1)}</a>', s)
        out.append(s)
    return "".join(out)


def image(alt, src, root, link):
    path = os.path.normpath(os.path.join(root, src))
    ext = os.path.splitext(path)[1].lower()
    if ext not in MIME or not os.path.isfile(path):
        raise MissingFigure(f"{src} (looked for {path})")
    with open(path, "rb") as f:
        data = f.read()
    if ext in MAGIC and not data.startswith(MAGIC[ext]):
        raise MissingFigure(f"{src} is not a {ext[1:].upper()} file")
    if not data:
        raise MissingFigure(f"{src} is empty")
    url = html.escape(src) if link else f"data:{MIME[ext]};base64," + \
        base64.b64encode(data).decode("ascii")
    return (f'<figure><img src="{url}" alt="{html.escape(alt)}" loading="eager">'
            f"<figcaption>{html.escape(alt)}</figcaption></figure>")


def table(rows, root, link):
    def cells(line):
        line = line.strip()
        if line.startswith("|"):
            line = line[1:]
        if line.endswith("|"):
            line = line[:-1]
        return [c.strip() for c in line.split("|")]

    head = cells(rows[0])
    body = [cells(r) for r in rows[2:]] if len(rows) > 1 and re.match(
        r"^\s*\|?\s*:?-+", rows[1]) else [cells(r) for r in rows[1:]]
    out = ["<table><thead><tr>" + "".join(f"<th>{inline(c, root, link)}</th>" for c in head) +
           "</tr></thead><tbody>"]
    for r in body:
        tds = []
        for c in r:
            cls = ' class="fail"' if "FAIL" in c else (' class="pass"' if c == "pass" else "")
            tds.append(f"<td{cls}>{inline(c, root, link)}</td>")
        out.append("<tr>" + "".join(tds) + "</tr>")
    out.append("</tbody></table>")
    return "\n".join(out)


def slug(text, used):
    """GitHub's heading anchors (report.md links to them): lower case, punctuation dropped,
    spaces to hyphens; repeats numbered."""
    s = re.sub(r"[^\w\- ]", "", text.lower(), flags=re.ASCII).replace(" ", "-") or "section"
    base, k = s, 2
    while s in used:
        s = f"{base}-{k}"
        k += 1
    used.add(s)
    return s


def convert(md, root, link):
    lines = md.splitlines()
    out, toc, used = [], [], set()
    title = "mesowall report"
    i = 0
    para = []

    def flush():
        if para:
            out.append("<p>" + " ".join(inline(p, root, link) for p in para) + "</p>")
            para.clear()

    while i < len(lines):
        line = lines[i]
        st = line.strip()
        if st.startswith("```"):
            flush()
            j = i + 1
            block = []
            while j < len(lines) and not lines[j].strip().startswith("```"):
                block.append(lines[j])
                j += 1
            out.append("<pre>" + html.escape("\n".join(block)) + "</pre>")
            i = j + 1
            continue
        m = re.match(r"^(#{1,6})\s+(.*)$", st)
        if m:
            flush()
            level, text = len(m.group(1)), m.group(2).strip()
            if level == 1 and title == "mesowall report":
                title = text
            anchor = slug(text, used)
            if level in (2, 3):
                toc.append((level, text, anchor))
            out.append(f'<h{level} id="{anchor}">{inline(text, root, link)}</h{level}>')
            i += 1
            continue
        if st.startswith("|"):
            flush()
            j = i
            rows = []
            while j < len(lines) and lines[j].strip().startswith("|"):
                rows.append(lines[j])
                j += 1
            out.append(table(rows, root, link))
            i = j
            continue
        if re.match(r"^[-*]\s+", st):
            flush()
            j = i
            items = []
            while j < len(lines) and re.match(r"^\s*[-*]\s+", lines[j]):
                item = re.sub(r"^\s*[-*]\s+", "", lines[j])
                j += 1
                while j < len(lines) and lines[j].startswith("  ") and lines[j].strip() and \
                        not re.match(r"^\s*[-*]\s+", lines[j]):
                    item += " " + lines[j].strip()
                    j += 1
                items.append(item)
            out.append("<ul>" + "".join(f"<li>{inline(t, root, link)}</li>" for t in items) +
                       "</ul>")
            i = j
            continue
        imgs = re.findall(r"!\[([^\]]*)\]\(([^)]+)\)", st)
        if imgs and re.sub(r"!\[[^\]]*\]\([^)]+\)", "", st).strip() == "":
            flush()
            out.extend(image(alt, src, root, link) for alt, src in imgs)
            i += 1
            continue
        if not st:
            flush()
        else:
            para.append(st)
        i += 1
    flush()
    nav = ""
    if toc:
        nav = "<nav><strong>Contents</strong><ul>" + "".join(
            f'<li style="margin-left:{(lv - 2) * 1.2}em"><a href="#{a}">{html.escape(t)}</a></li>'
            for lv, t, a in toc) + "</ul></nav>"
    body = "\n".join(out)
    # The contents after the first heading and its notes (before the first h2).
    k = body.find("<h2")
    body = body[:k] + nav + "\n" + body[k:] if k >= 0 else nav + body
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            f"<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
            f"<title>{html.escape(title)}</title>\n<style>{CSS}</style>\n</head>\n<body>\n"
            f"{body}\n</body>\n</html>\n")


def unreferenced_figures(md, root):
    """Markdown for the PNGs in the results folder and its case folders (one level down) that
    report.md does not show (e.g. a peel case's rendered strip), so the page has every figure."""
    shown = {os.path.normpath(src) for _, src in re.findall(r"!\[([^\]]*)\]\(([^)]+)\)", md)}
    groups = []
    for d in [""] + sorted(e for e in os.listdir(root) if os.path.isdir(os.path.join(root, e))):
        names = sorted(f for f in os.listdir(os.path.join(root, d)) if f.endswith(".png")
                       and os.path.normpath(os.path.join(d, f)) not in shown)
        if names:
            groups.append((d, names))
    if not groups:
        return ""
    out = ["", "## Other figures", "",
           "Figures in the results folder that the sections above do not show.", ""]
    for d, names in groups:
        out += [f"### {d or 'results folder'}", ""]
        out += [f"![{os.path.splitext(n)[0]}]({os.path.join(d, n) if d else n})" for n in names]
        out.append("")
    return "\n".join(out) + "\n"


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    link = "--link" in argv[1:]
    if len(args) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    root = args[0]
    src = os.path.join(root, "report.md")
    if not os.path.isfile(src):
        print(f"report_html: no {src}", file=sys.stderr)
        return 1
    with open(src, encoding="utf-8") as f:
        md = f.read()
    md += unreferenced_figures(md, root)
    try:
        page = convert(md, root, link)
    except MissingFigure as e:
        print(f"report_html: {src}: figure {e}; report.html not written", file=sys.stderr)
        return 1
    dst = os.path.join(root, "report.html")
    tmp = dst + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(page)
    os.replace(tmp, dst)
    print(dst)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
