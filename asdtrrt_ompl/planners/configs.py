"""Planner setups: one YAML file per configured planner (``planner``, ``name``, ``params``).

The defaults ship inside the package (``asdtrrt_ompl/data/planners/*.yaml``, read with
:mod:`importlib.resources`, so a non-editable install finds them); the repository's top-level
``planners/`` points at the same files for users to read and copy.  A user's own directory
of planner files is passed as ``--planner-dir``.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import sys
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import ompl.base as ob

from asdtrrt_ompl.errors import ProblemError, quoted
from asdtrrt_ompl.planners.first_solution import OPTIMIZING_PLANNERS
from asdtrrt_ompl.planners.pipeline import POSTPROCESSORS, PostProcessed
from asdtrrt_ompl.planners.registry import (
    DISPLAY_NAME,
    make_planner,
    planner_names,
    planner_params,
    planner_table,
)
from asdtrrt_ompl.problem.fields import read_yaml, show


def default_planner_dir() -> Path:
    """The planner files shipped with the package."""
    return Path(str(resources.files("asdtrrt_ompl") / "data" / "planners"))


def load_reference(ref: str) -> Callable:
    """Import ``"package.module:name"`` or ``"/path/to/file.py:name"``.

    A file is imported once per process under a name derived from its path, so spawned
    and Dask workers that receive the same reference get the same object.
    """
    module_name, sep, attr = ref.rpartition(":")
    if not sep or not module_name or not attr:
        raise ValueError(f"bad import reference {ref!r} (expected 'module:name')")
    if module_name.endswith(".py"):
        path = Path(module_name).resolve()
        key = "_bench_ref_" + hashlib.sha1(str(path).encode()).hexdigest()[:12]
        module = sys.modules.get(key)
        if module is None:
            spec = importlib.util.spec_from_file_location(key, path)
            if spec is None or spec.loader is None:
                raise ValueError(f"cannot import {path}")
            module = importlib.util.module_from_spec(spec)
            sys.modules[key] = module
            spec.loader.exec_module(module)
    else:
        module = importlib.import_module(module_name)
    return getattr(module, attr)


@dataclass(frozen=True)
class PlannerConfig:
    """One planner setup from ``planners/*.yaml`` (or made in code, e.g. by a test).

    Frozen and picklable: the benchmark sends it to worker processes and Dask workers.

    Attributes
    ----------
    display_name : str
        The name the benchmark database shows (the ``name`` field; default: the planner).
    planner : str
        The name :func:`make_planner` resolves.
    params : tuple of (str, value) pairs
        OMPL-named parameters, sorted by name.
    source : str
        The file it came from.
    factory : str, optional
        ``"module:callable"`` or ``"/path/file.py:callable"`` (:func:`load_reference`),
        called as ``factory(si, **params)`` instead of :func:`make_planner`, for planners
        outside the registry (e.g. defined in a test).
    postprocess : str, optional
        A post-processor run on the planner's solution inside its solve
        (:class:`~asdtrrt_ompl.planners.pipeline.PostProcessed`: ``"simplify"`` = OMPL's
        PathSimplifier, ``"cut"`` = :func:`~asdtrrt_ompl.planners.cuts.shorten`), so
        the pipeline is timed and recorded as one planner.
    post_budget : float
        Seconds given to the post-processor.
    seed_group : str, optional
        The name run seeds are derived from instead of the display name (:attr:`seed_name`):
        setups that share a group draw the same seed in the same run, so a study comparing
        them is paired run by run.
    """

    display_name: str
    planner: str
    params: tuple[tuple[str, Any], ...] = ()
    source: str = ""
    factory: str | None = None
    postprocess: str | None = None
    post_budget: float = 1.0
    seed_group: str | None = None

    @property
    def seed_name(self) -> str:
        """The name the benchmark derives this setup's run seeds from: :attr:`seed_group`,
        else the display name (each setup its own random streams)."""
        return self.seed_group or self.display_name

    @property
    def kwargs(self) -> dict[str, Any]:
        """The parameters as a fresh dict."""
        return dict(self.params)

    @property
    def optimizing(self) -> bool:
        """A registry planner that optimises the path (its protocol sets the objective)."""
        return self.factory is None and self.planner in OPTIMIZING_PLANNERS

    def make(self, si: ob.SpaceInformation, **overrides: Any) -> ob.Planner:
        """Make the planner; ``overrides`` (e.g. a problem's ``range``) win over the file.

        With :attr:`postprocess` the result is a
        :class:`~asdtrrt_ompl.planners.pipeline.PostProcessed` around the planner (its
        ``inner``), named :attr:`display_name`.
        """
        if self.factory is not None:
            planner = load_reference(self.factory)(si, **{**self.kwargs, **overrides})
        else:
            planner = make_planner(self.planner, si, **{**self.kwargs, **overrides})
        if self.postprocess is not None:
            return PostProcessed(planner, self.postprocess, self.post_budget,
                                 name=self.display_name)
        if planner.getName() != self.display_name:
            planner.setName(self.display_name)
        return planner


def load_planner_config(path: str | Path) -> PlannerConfig:
    """Read and check one planner file.

    Schema: ``planner`` (a registry name), optional ``name`` (the display name),
    ``params`` (OMPL-named parameters) and ``postprocess: {method: simplify|cut, budget: s}``.

    Raises
    ------
    ProblemError
        One line naming the file and the field: unknown keys, an unknown planner (listing
        the known ones), an unknown parameter of that planner, or a value that is not a
        number, a boolean or a string.
    """
    fields, _ = read_yaml(path)
    planner = fields.string("planner")
    known = planner_names()
    if planner not in known:
        raise fields.error("planner", f"unknown planner {quoted(planner)}; known planners: "
                           + ", ".join(known))
    display = fields.name("name", planner).strip()
    block = fields.sub("params", {})
    accepted = planner_params(planner)
    params = []
    for key in block.data:
        if not isinstance(key, str):
            raise block.error(str(key), "parameter names must be strings")
        value = block.raw(key)
        if not isinstance(value, bool | str | int | float):
            raise block.error(key, f"expected a number, true/false or a string, got "
                                   f"{show(value)}")
        if key == DISPLAY_NAME:
            raise block.error(key, "set the display name with the top-level 'name' field")
        table = planner_table(planner)
        if table is not None and key in table.renamed:
            raise block.error(key, f"renamed to {table.renamed[key]}")
        if accepted is not None and key not in accepted:
            raise block.error(key, f"unknown parameter of {planner} (known: "
                              + (", ".join(sorted(accepted)) or "none") + ")")
        if table is not None and key in table:
            try:
                value = table[key].coerce(value)
            except ValueError as exc:
                raise block.error(key, str(exc)) from None
        params.append((key, value))
    method, budget = None, 1.0
    if fields.has("postprocess"):
        post = fields.sub("postprocess")
        method = post.string("method", choices=sorted(POSTPROCESSORS))
        budget = post.number("budget", 1.0, minimum=1e-6)
        post.reject_unknown()
    fields.reject_unknown()
    return PlannerConfig(display_name=display, planner=planner, params=tuple(sorted(params)),
                         source=str(path), postprocess=method, post_budget=float(budget))


def load_planner_configs(directory_or_files: str | Path | Iterable[str | Path]
                         ) -> list[PlannerConfig]:
    """Read planner files: a directory (its ``*.yaml``, sorted) or a list of files.

    Display names must be unique across the files, since each names one planner in the
    benchmark database.
    """
    if isinstance(directory_or_files, str | Path):
        root = Path(directory_or_files)
        if root.is_dir():
            files = sorted(root.glob("*.yaml"))
            if not files:
                raise ProblemError(f"{root}: no planner files (*.yaml) in this directory")
        else:
            files = [root]
    else:
        files = [Path(f) for f in directory_or_files]
    configs: list[PlannerConfig] = []
    seen: dict[str, str] = {}
    for file in files:
        config = load_planner_config(file)
        if config.display_name in seen:
            raise ProblemError(f"{file}: name: display name {quoted(config.display_name)} is "
                               f"already used by {seen[config.display_name]}")
        seen[config.display_name] = str(file)
        configs.append(config)
    return configs
