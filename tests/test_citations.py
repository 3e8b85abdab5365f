"""The paper's equations are cited one way everywhere: ``eq (N)``, or ``eqs (N)-(M)`` for a
range, so that ``grep "eq (22)"`` finds every mention of eq (22) (a list is written
``eq (8) and eq (11)``).

Checked over the repository's own text (code, tests, docs, problem and planner files; the
generated ``results/`` are left out): any other spelling — ``eq 22``, ``Eq (22)``,
``eqs 10-12``, ``eqs (8), (11)``, an identifier such as ``derating_eq22`` — fails.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SUFFIXES = {".py", ".md", ".yaml", ".yml", ".txt", ".toml"}
SKIP_DIRS = {"results", ".git", "build", "dist", "__pycache__", ".pytest_cache", ".ruff_cache",
             ".hypothesis"}

#: A word "eq"/"eqs" in any case, not a code attribute (``x.eq(3)``) or a keyword
#: (``eq=False``), or an "eq" glued to a number inside an identifier.
MENTION = re.compile(r"(?<![.\w])(eqs?)\b(?![=(])|(?i:[a-z_]eqs?_?\d)", re.IGNORECASE)
ALLOWED = re.compile(r"eq \(\d+\)(?!-\()|eqs \(\d+\)-\(\d+\)")


def bad_citations(text: str) -> list[str]:
    """The mentions in ``text`` that are not ``eq (N)`` / ``eqs (N)-(M)``, with context."""
    out = []
    for m in MENTION.finditer(text):
        start = m.start(1) if m.group(1) else m.start()
        if m.group(1) and ALLOWED.match(text, start):
            continue
        out.append(text[max(0, start - 20):start + 30].replace("\n", " "))
    return out


def _files():
    for path in sorted(ROOT.rglob("*")):
        rel = path.relative_to(ROOT)
        if path.is_file() and path.suffix in SUFFIXES and not (set(rel.parts) & SKIP_DIRS) \
                and not any(p.endswith(".egg-info") for p in rel.parts):
            if path != Path(__file__).resolve():      # this file's examples are deliberate
                yield path


@pytest.mark.parametrize("text", [
    "eq 22", "Eq (22)", "eqs 10-12", "eqs (10)-12", "eqs (8), (11)", "eq. (3)",
    "derating_eq22", "EQ (4)", "eqs (19)–(20)", "eqs 4/6", "eq (10)-(12)",
])
def test_other_forms_are_caught(text):
    assert bad_citations(f"see {text} here")


@pytest.mark.parametrize("text", [
    "see eq (22).", "eqs (10)-(12) off", "(eq (9); attraction eq (7))", "df.eq(3).all()",
    "dataclass(eq=False)", "equal", "sequence", "eq (8) and eq (11)",
])
def test_the_one_form_passes(text):
    assert not bad_citations(text)


def test_every_citation_in_the_repository_has_the_one_form():
    bad = []
    for path in _files():
        bad += [f"{path.relative_to(ROOT)}: ...{c}..."
                for c in bad_citations(path.read_text(encoding="utf-8", errors="replace"))]
    assert not bad, "equations cited another way than eq (N) / eqs (N)-(M):\n" + "\n".join(bad)
