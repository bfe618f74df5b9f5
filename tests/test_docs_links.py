"""Every relative link in README.md and docs/**/*.md points to a file that exists.

Pages move (issue 19 split docs/validation-walls.md into docs/validation/); this keeps a move from
leaving a broken link behind. Web links (http, https, mailto) and in-page anchors are not checked,
nor links inside code blocks or code spans, which are text, not links.
"""
from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = sorted([ROOT / "README.md", *(ROOT / "docs").rglob("*.md")])

INLINE_LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
REFERENCE_LINK = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s+.*)?$")
CODE_SPAN = re.compile(r"(`+).*?\1")
WEB = re.compile(r"^[a-z][a-z0-9+.-]*:", re.IGNORECASE)


def link_targets(text: str) -> list[tuple[int, str]]:
    """(line number, target) of each link outside code: inline, image and reference-style links."""
    found, fenced = [], False
    for number, line in enumerate(text.splitlines(), start=1):
        if line.lstrip().startswith(("```", "~~~")):
            fenced = not fenced
            continue
        if fenced:
            continue
        line = CODE_SPAN.sub("", line)
        found += [(number, m.group(1)) for m in INLINE_LINK.finditer(line)]
        found += [(number, m.group(1)) for m in REFERENCE_LINK.finditer(line)]
    return found


def broken_links(page: Path, root: Path = ROOT) -> list[str]:
    """'page:line: target' for each relative link of `page` whose file does not exist."""
    broken = []
    for number, target in link_targets(page.read_text(encoding="utf-8")):
        path = target.split("#", 1)[0]
        if not path or WEB.match(path):
            continue
        resolved = (page.parent / path).resolve()
        if resolved.exists():
            continue
        broken.append(f"{page.relative_to(root)}:{number}: {target}")
    return broken


def test_the_link_finder_sees_links_and_skips_code_web_and_anchors():
    text = ("See [a](a.md), ![fig](../figures/x.png \"title\") and [b](b.md#part).\n"
            "`[not](code.md)` [web](https://example.org) [here](#anchor)\n"
            "```\n[inside](fence.md)\n```\n[ref]: c.md\n")
    assert [t for _, t in link_targets(text)] == ["a.md", "../figures/x.png", "b.md#part",
                                                  "https://example.org", "#anchor", "c.md"]


def test_a_missing_file_is_reported(tmp_path):
    page = tmp_path / "page.md"
    (tmp_path / "there.md").write_text("x")
    page.write_text("[ok](there.md) [gone](missing.md#x) [web](http://a.b) [top](#t)\n")
    assert broken_links(page, root=tmp_path) == ["page.md:1: missing.md#x"]


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_relative_link_points_to_a_file_that_exists(page):
    assert broken_links(page) == []
