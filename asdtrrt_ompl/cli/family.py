"""The ``family`` command: draw a roadway family and write its scenes.

    python -m asdtrrt_ompl family problems/roadway-family.yaml --out DIR [--count N] [--jobs N]

Writes one ordinary roadway problem file per scene (``<family>-<kk>.yaml``: ``check``,
``plan``, ``view`` and ``benchmark/run.py`` take any of them) and ``family.json`` (every
scene's drawn parameters, its corridor opening, its redraws and why each refused draw was
refused) into ``--out`` (new or empty).  Same family file, same bytes.
"""

from __future__ import annotations

import sys

from asdtrrt_ompl.outputs.safe_dir import Layout, OutputDir

TOOL = "asdtrrt family"


def family_command(args) -> int:
    """Generate and write the family; exit 0 (bad input raises, as every command's)."""
    from asdtrrt_ompl.cli.bench import local_job_limit
    from asdtrrt_ompl.errors import UsageError
    from asdtrrt_ompl.problem.family import load_family
    from asdtrrt_ompl.task.family import generate_family, write_family

    most = local_job_limit()
    if args.jobs > most:
        raise UsageError(f"--jobs {args.jobs}: at most {most} processes at once on this "
                         "machine (4 per CPU)")
    spec = load_family(args.problem)
    outputs = OutputDir(args.out, TOOL, Layout(exclusive=True), "new").check()
    say = (lambda line: None) if args.quiet else (
        lambda line: print(f"family: {line}", file=sys.stderr))
    family = generate_family(spec, args.count, say=say, workers=args.jobs)
    outputs.open()
    try:
        write_family(family, outputs.write_text)
        outputs.set_status("complete")
    except BaseException:
        outputs.discard()
        raise
    print(f"wrote {len(family.scenes)} scenes of {spec.name} and family.json into "
          f"{outputs.root}/ ({family.redraws} refused draws redrawn)")
    return 0


__all__ = ["TOOL", "family_command"]
