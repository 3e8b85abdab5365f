"""Work a benchmark job does after its campaign, owned by the layer above ``bench/``.

The layer above (the roadway's whole task, a family's losses, say) passes
:class:`FollowUp` objects to :func:`~asdtrrt_ompl.bench.job.run_job`.  They run in the job's
process once the campaign is done (:func:`run_follow_ups`), write their own files and add a
section of ``summary.md``; a resumed job carries their manifest entries over, so a follow-up
can continue its own numbering.
"""

from __future__ import annotations

import abc
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from asdtrrt_ompl.bench.job_protocol import Job, JobRequest
from asdtrrt_ompl.outputs.safe_dir import OutputDir


@dataclass(frozen=True)
class FinishedJob:
    """What a :class:`FollowUp` gets once the campaign is done: the job, where it wrote,
    and how to talk to the user.

    Attributes
    ----------
    request : JobRequest
    job : Job
    outputs : OutputDir
        The job's output directory (open; claim files there before writing them).
    meta : dict
        The manifest entries of the campaign being resumed (empty for a new campaign).
    should_stop : callable
        True once a stop was requested (poll it between pieces of work).
    say : callable
        Prints one line for the user.
    """

    request: JobRequest
    job: Job
    outputs: OutputDir
    meta: dict
    should_stop: Callable[[], bool]
    say: Callable[[str], None]


class FollowUp(abc.ABC):
    """Work a job does in its own process after its campaign, owned by the layer above
    ``bench/``, which passes it to :func:`run_job`.

    It runs only when the campaign was not stopped and :meth:`wanted` says so, writes its
    own files (listed in :attr:`files`, part of the job's output layout) and keeps its own
    manifest entries (``outputs.set_meta``; a resumed job carries them over).
    """

    #: Files it writes into the output directory.
    files: tuple[str, ...] = ()
    #: Its section leads ``summary.md`` (before the campaign's tables) instead of following.
    leads: bool = False

    def process_seed(self, job: Job, meta: dict) -> int | None:
        """OMPL's global seed the job's process must have for this work, or None.

        The job fixes it before anything draws from OMPL's global RNG (checking the
        experiments does), since it can be set only once per process; ``meta`` as in
        :class:`FinishedJob`.
        """
        return None

    def wanted(self, request: JobRequest, kind: str) -> bool:
        """Whether it runs for ``request`` on a problem of ``kind`` (``"roadway"``, ...)."""
        return True

    @abc.abstractmethod
    def run(self, done: FinishedJob) -> str:
        """Do the work; return a section of ``summary.md`` (Markdown, "" for none)."""


def process_seed(follow_ups: Sequence[FollowUp], job: Job, meta: dict) -> int | None:
    """OMPL's global seed the first follow-up that needs one asks for (None if none does)."""
    seeds = [s for s in (f.process_seed(job, meta) for f in follow_ups) if s is not None]
    return seeds[0] if seeds else None


def run_follow_ups(done: FinishedJob, follow_ups: Sequence[FollowUp], kind: str
                   ) -> tuple[list[str], list[str]]:
    """Run the follow-ups wanted for a problem of ``kind``; their ``summary.md`` sections as
    ``(following, leading)``: those after the campaign's tables, those before."""
    ran = [(f.leads, text) for f in follow_ups
           if f.wanted(done.request, kind) and (text := f.run(done))]
    return [text for leads, text in ran if not leads], [text for leads, text in ran if leads]


__all__ = ["FinishedJob", "FollowUp", "process_seed", "run_follow_ups"]
