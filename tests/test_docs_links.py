"""Every relative link in ``README.md`` and ``docs/*.md`` names a file or directory of the
repository, and every ``#anchor`` names a heading of the page it points to (GitHub's
anchors: the heading in lower case, punctuation dropped, spaces as hyphens).

The README is a map: a page moved or renamed without its links is caught here.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

#: ``[text](target)`` or ``![alt](target)``; the target ends at the first space or ``)``.
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
FENCE = re.compile(r"^(```|~~~).*?^\1", re.S | re.M)
INLINE_CODE = re.compile(r"`[^`\n]*`")
HEADING = re.compile(r"^#{1,6}\s+(.*?)\s*#*\s*$", re.M)


def _pages() -> list[Path]:
    return [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


def _prose(text: str) -> str:
    """``text`` without fenced code blocks (a link there is an example, not a link)."""
    return FENCE.sub("", text)


def links(text: str) -> list[str]:
    """The link targets of a Markdown text, outside code blocks and inline code."""
    return LINK.findall(INLINE_CODE.sub("", _prose(text)))


def anchor(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, markup and punctuation dropped, spaces to
    hyphens (each space is one hyphen, so ``a & b`` gives ``a--b``)."""
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", heading)     # a link: its text
    text = text.replace("`", "").strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path: Path) -> set[str]:
    """The anchors of a Markdown file's headings (outside code blocks)."""
    return {anchor(h) for h in HEADING.findall(_prose(path.read_text(encoding="utf-8")))}


def broken_links(page: Path) -> list[str]:
    """The relative links of ``page`` that name no file or directory of the repository, lead
    outside it, or name an anchor its target does not have."""
    out = []
    for target in links(page.read_text(encoding="utf-8")):
        if re.match(r"[a-z][a-z0-9+.-]*:", target, re.I):       # http:, https:, mailto: ...
            continue
        path_part, _, frag = target.partition("#")
        dest = (page.parent / path_part).resolve() if path_part else page
        if not dest.is_relative_to(ROOT):
            out.append(f"{target}: outside the repository")
        elif not dest.exists():
            out.append(f"{target}: no such file")
        elif frag and (dest.is_dir() or dest.suffix != ".md"):
            out.append(f"{target}: an anchor into a file that is not Markdown")
        elif frag and frag not in anchors(dest):
            out.append(f"{target}: no heading with that anchor in {dest.relative_to(ROOT)}")
    return out


@pytest.mark.parametrize("page", _pages(), ids=lambda p: str(p.relative_to(ROOT)))
def test_every_relative_link_resolves(page):
    assert broken_links(page) == []


def test_the_readme_links_every_docs_page():
    readme = ROOT / "README.md"
    linked = {(readme.parent / t.partition("#")[0]).resolve()
              for t in links(readme.read_text(encoding="utf-8"))}
    assert [p.name for p in sorted((ROOT / "docs").glob("*.md")) if p not in linked] == []


def test_broken_links_are_found(tmp_path, monkeypatch):
    monkeypatch.setattr(sys.modules[__name__], "ROOT", tmp_path)
    (tmp_path / "there.md").write_text("# A heading: with `code`\n")
    page = tmp_path / "page.md"
    page.write_text(
        "[ok](there.md) [ok](there.md#a-heading-with-code) [ok](#mine) [web](https://x.org)\n"
        "`[code](missing-in-code.md)`\n```\n[fenced](missing-in-fence.md)\n```\n"
        "[gone](missing.md) [bad anchor](there.md#nope) [out](../elsewhere.md)\n"
        "## Mine\n")
    assert broken_links(page) == [
        "missing.md: no such file",
        "there.md#nope: no heading with that anchor in there.md",
        "../elsewhere.md: outside the repository",
    ]


@pytest.mark.parametrize("heading, expected", [
    ("Headline results", "headline-results"),
    ("Using AS-DTRRT in your own OMPL problem", "using-as-dtrrt-in-your-own-ompl-problem"),
    ("3-D replay and the ROS / MoveIt export", "3-d-replay-and-the-ros--moveit-export"),
    ("The roadway problem (`problems/roadway.yaml`)", "the-roadway-problem-problemsroadwayyaml"),
])
def test_anchors_are_githubs(heading, expected):
    assert anchor(heading) == expected
