"""Check every internal link of the built site, with no network.

    python docs/check_links.py docs/_build/html

Reads every ``.html`` file under the folder and checks each ``href`` and ``src`` that
points inside the site: the file exists and, for ``page.html#anchor``, the page has an
element with that ``id`` (or an ``<a name>``). Links with a scheme (``https:``,
``mailto:``, ``tcp:``) are external: they are counted, not fetched; ``file:`` is
broken. Files under ``_static/`` (the theme's and MathJax's) are targets, not pages.
Exits 1 listing each broken link.
"""

from __future__ import annotations

import os
import sys
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import SplitResult, unquote, urlsplit

ATTRIBUTES = {"href", "src"}


class _Page(HTMLParser):
    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.ids: set[str] = set()
        self.links: list[tuple[str, str]] = []  # (tag, url)

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        for name, value in attrs:
            if value is None:
                continue
            if name == "id" or (tag == "a" and name == "name"):
                self.ids.add(value)
            elif name in ATTRIBUTES:
                self.links.append((tag, value))


def parse(path: Path) -> _Page:
    page = _Page()
    page.feed(path.read_text(encoding="utf-8", errors="replace"))
    return page


def check(root: Path) -> tuple[list[str], int, int]:
    """Broken links as messages, the number of internal links checked, of external ones."""
    root = root.resolve()
    top = str(root)
    # _static holds the theme's and MathJax's own files (template fragments among them)
    pages = {str(p): parse(p) for p in root.rglob("*.html")
             if p.relative_to(root).parts[0] != "_static"}
    broken: list[str] = []
    internal = external = 0
    verdicts: dict[tuple[str, str], str | None] = {}  # (folder, url) -> problem or None
    for path, page in sorted(pages.items()):
        folder = os.path.dirname(path)
        for tag, url in page.links:
            parts = urlsplit(url)
            if parts.scheme or url.startswith("//"):
                if parts.scheme == "file":
                    broken.append(f"{os.path.relpath(path, top)}: <{tag}> {url}: a file: URL")
                elif parts.scheme not in ("data", "javascript"):
                    external += 1
                continue
            internal += 1
            key = (folder if parts.path else path, url)
            if key not in verdicts:
                verdicts[key] = _problem(top, path, folder, parts, pages)
            if verdicts[key]:
                broken.append(f"{os.path.relpath(path, top)}: <{tag}> {url}: {verdicts[key]}")
    return broken, internal, external


def _problem(top: str, path: str, folder: str, parts: SplitResult,
             pages: dict[str, _Page]) -> str | None:
    target = path if not parts.path else os.path.normpath(
        os.path.join(folder, unquote(parts.path)))
    if os.path.isdir(target):
        target = os.path.join(target, "index.html")
    if target != top and not target.startswith(top + os.sep):
        return "points outside the site"
    if not os.path.isfile(target):
        return "no such file"
    fragment = unquote(parts.fragment)
    if fragment and target.endswith(".html"):
        ids = pages[target].ids if target in pages else parse(Path(target)).ids
        if fragment not in ids:
            return f"no anchor #{fragment}"
    return None


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print("usage: python docs/check_links.py BUILT_HTML_FOLDER", file=sys.stderr)
        return 2
    root = Path(argv[0])
    if not (root / "index.html").is_file():
        print(f"{root}: no index.html (build the site first: bash docs/build)",
              file=sys.stderr)
        return 2
    broken, internal, external = check(root)
    for line in broken:
        print(f"broken link: {line}", file=sys.stderr)
    print(f"links: {internal} internal checked, {len(broken)} broken; "
          f"{external} external not fetched")
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
