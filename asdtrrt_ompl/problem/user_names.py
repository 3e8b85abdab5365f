"""Names a user gives (problems, planners, scene objects, key poses, joints, URDF robots)
checked once for what every output can hold.

A name ends up in file names, log lines, CSV headers and the benchmark database; a control
character there breaks a line-based log or the database build (a planner named with a
newline once ran to the end and then failed the build with ``ValueError``), a lone
surrogate cannot be written as UTF-8, and a bidirectional override makes a log line read
otherwise than it is.  :func:`name_fault` says what is wrong with a name, or None; the
readers of each file raise it as their one-line error naming the file and the field.
"""

from __future__ import annotations

import unicodedata

from asdtrrt_ompl.errors import quoted

#: Longest name [characters] (the longest value of a problem file too).
MAX_NAME_CHARS = 10_000

#: Unicode categories refused in a name: controls, lone surrogates, line and paragraph
#: separators.
_REFUSED_CATEGORIES = ("Cc", "Cs", "Zl", "Zp")
#: Bidirectional embeddings, overrides and isolates (category Cf, refused too).
_BIDI_CONTROLS = frozenset("\u202a\u202b\u202c\u202d\u202e\u2066\u2067\u2068\u2069")


def name_fault(name: str) -> str | None:
    """What makes ``name`` unusable as a name (empty, too long, a control character), or
    None.  The text quotes the offending character, never the whole name."""
    if not name.strip():
        return "a name must not be empty"
    if len(name) > MAX_NAME_CHARS:
        return f"a name of {len(name)} characters (at most {MAX_NAME_CHARS})"
    for i, ch in enumerate(name):
        if ch in _BIDI_CONTROLS or unicodedata.category(ch) in _REFUSED_CATEGORIES:
            return (f"a name must not contain control characters: {quoted(ch)} "
                    f"(U+{ord(ch):04X}) at character {i + 1} of {quoted(name, 40)}")
    return None


__all__ = ["MAX_NAME_CHARS", "name_fault"]
