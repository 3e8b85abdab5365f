"""Every error of the package raised in a hostile test is one line of at most
:data:`asdtrrt_ompl.errors.MAX_MESSAGE_CHARS` characters, whatever the input quoted in it.

An autouse fixture records each :class:`~asdtrrt_ompl.errors.AsdtrrtError` made while a
test runs (in this process; the tests that run a command in a child process check its
stderr themselves) and fails the test for any message that breaks the rule.
"""

from __future__ import annotations

import pytest

from asdtrrt_ompl.errors import MAX_MESSAGE_CHARS, AsdtrrtError


@pytest.fixture(autouse=True)
def every_error_is_one_bounded_line(monkeypatch):
    messages: list[str] = []
    made = AsdtrrtError.__init__

    def recording(self, *args):
        made(self, *args)
        messages.append(str(self))

    monkeypatch.setattr(AsdtrrtError, "__init__", recording)
    yield messages
    bad = [m for m in messages if len(m.splitlines()) > 1 or len(m) > MAX_MESSAGE_CHARS]
    assert not bad, f"{len(bad)} error messages of several lines or over " \
                    f"{MAX_MESSAGE_CHARS} characters, the first: {bad[0][:300]!r}"
