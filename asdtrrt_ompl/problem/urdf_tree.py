"""Robot XML files (URDF, SRDF) read within bounds, and the URDF's link tree checked.

Both are read by :func:`read_robot_xml` the way :func:`asdtrrt_ompl.problem.fields.read_yaml`
reads a problem file: at most :data:`MAX_ROBOT_XML_BYTES` (checked on the size before
reading, and on what was read), with a one-line error for a file that cannot be read or is
not XML.

:func:`link_tree` checks a URDF's ``<link>``/``<joint>`` structure before anything walks
it (the problem's chain walk here, Pinocchio's reader in the model layer, which recurses
once per link and ends the process with a segmentation fault on a chain of a few thousand
links, checked on pin 4.1): every link and joint named, no name twice, at most
:data:`MAX_URDF_LINKS` links and as many joints, every joint's parent and child a link of
the file, no link the child of two joints, no cycle, one root link, and no link deeper than
:data:`MAX_URDF_DEPTH` joints below the root.  Each failure is a :class:`ProblemError`
without the file's name (the caller adds it); names are quoted by
:func:`asdtrrt_ompl.errors.quoted`.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from asdtrrt_ompl.errors import ProblemError, quoted

#: Largest URDF or SRDF read [bytes] (those of a six-joint arm are a few kB).
MAX_ROBOT_XML_BYTES = 4_000_000
#: Most links of a URDF (and most joints); a six-joint arm has a few tens.
MAX_URDF_LINKS = 1000
#: Most joints from the root link to any link (Pinocchio's reader recurses this deep).
MAX_URDF_DEPTH = 100
#: Names listed in a message before "...".
_LISTED = 5


def read_robot_xml(path: Path, limit: int = MAX_ROBOT_XML_BYTES) -> ET.Element:
    """The root element of a URDF or SRDF file of at most ``limit`` bytes.

    Raises
    ------
    ProblemError
        ``<path>: <what is wrong>`` (too large, unreadable, not XML).
    """
    try:
        size = path.stat().st_size
        if size > limit:
            raise ProblemError(f"{path}: file too large ({size} bytes; at most {limit})")
        with path.open("rb") as fh:
            data = fh.read(limit + 1)
    except OSError as exc:
        raise ProblemError(f"{path}: cannot be read ({exc.strerror or exc})") from None
    if len(data) > limit:                         # grew while we looked
        raise ProblemError(f"{path}: file too large (more than {limit} bytes)")
    try:
        return ET.fromstring(data)
    except ET.ParseError as exc:
        raise ProblemError(f"{path}: not XML ({exc})") from None


@dataclass(frozen=True)
class LinkTree:
    """A URDF's checked tree: its root link, its links in file order, each non-root link's
    joint to its parent, and the joints by name."""

    root: str
    links: tuple[str, ...]
    parent_joint: dict[str, ET.Element]
    joints: dict[str, ET.Element]

    def parent_of(self, link: str) -> str:
        """The parent link of a non-root link."""
        return self.parent_joint[link].find("parent").get("link")

    def path_to(self, link: str) -> list[ET.Element]:
        """The joints from the root to ``link``, root first (at most MAX_URDF_DEPTH)."""
        chain = []
        while link in self.parent_joint:
            chain.append(self.parent_joint[link])
            link = self.parent_of(link)
        chain.reverse()
        return chain


def _listed(names: list[str]) -> str:
    shown = ", ".join(quoted(n, 30) for n in names[:_LISTED])
    return shown + (", ..." if len(names) > _LISTED else "")


def _names(elements: list[ET.Element], kind: str) -> list[str]:
    names, seen = [], set()
    for el in elements:
        name = el.get("name")
        if not name:
            raise ProblemError(f"<{kind}> number {len(names) + 1} has no name")
        if name in seen:
            raise ProblemError(f"{kind} {quoted(name)} is defined twice")
        seen.add(name)
        names.append(name)
    return names


def link_tree(root: ET.Element) -> LinkTree:
    """Check the link tree of the URDF whose root element is ``root`` (module docstring).

    Raises
    ------
    ProblemError
        One line without the file's name.
    """
    link_elements, joint_elements = root.findall("link"), root.findall("joint")
    for kind, found in (("links", link_elements), ("joints", joint_elements)):
        if len(found) > MAX_URDF_LINKS:
            raise ProblemError(f"{len(found)} {kind} (at most {MAX_URDF_LINKS}: a six-joint "
                               "arm has a few tens)")
    links = _names(link_elements, "link")
    names = _names(joint_elements, "joint")
    known = set(links)
    parent_joint: dict[str, ET.Element] = {}
    for name, el in zip(names, joint_elements, strict=True):
        ends = []
        for end in ("parent", "child"):
            sub = el.find(end)
            link = None if sub is None else sub.get("link")
            if not link:
                raise ProblemError(f"joint {quoted(name)} has no {end} link")
            if link not in known:
                raise ProblemError(f"joint {quoted(name)}: its {end} {quoted(link)} is not a "
                                   "link of the file")
            ends.append(link)
        parent, child = ends
        if parent == child:
            raise ProblemError(f"joint {quoted(name)} joins link {quoted(child)} to itself")
        if child in parent_joint:
            raise ProblemError(f"link {quoted(child)} has two parents (joints "
                               f"{quoted(parent_joint[child].get('name'))} and {quoted(name)})")
        parent_joint[child] = el
    parent_link = {child: el.find("parent").get("link") for child, el in parent_joint.items()}
    depth: dict[str, int] = {}
    for link in links:
        _measure(link, parent_link, depth)
    roots = [n for n in links if n not in parent_joint]
    if len(roots) != 1:
        raise ProblemError(f"expected one root link, found {len(roots)}"
                           + (f" ({_listed(roots)})" if roots else ""))
    return LinkTree(root=roots[0], links=tuple(links), parent_joint=parent_joint,
                    joints=dict(zip(names, joint_elements, strict=True)))


def _measure(link: str, parent_link: dict[str, str], depth: dict[str, int]) -> None:
    """Record in ``depth`` the joints from the root to ``link`` and to each link between;
    raise on a cycle or too deep a tree.  Iterative and memoised: every link is walked
    once, and a hostile chain cannot exhaust Python's stack either."""
    path, on_path = [], set()
    while link not in depth and link in parent_link:
        if link in on_path:
            cycle = path[path.index(link):] + [link]
            shown = " -> ".join(quoted(n, 30) for n in reversed(cycle[-_LISTED - 1:]))
            raise ProblemError(f"the joints form a cycle ({shown}"
                               + (", ..." if len(cycle) > _LISTED + 1 else "") + ")")
        path.append(link)
        on_path.add(link)
        link = parent_link[link]
    base = depth.setdefault(link, 0)             # a root, or a link measured before
    for k, name in enumerate(reversed(path), start=1):
        if base + k > MAX_URDF_DEPTH:
            raise ProblemError(f"link {quoted(name)} is {base + k} joints below the root "
                               f"(at most {MAX_URDF_DEPTH})")
        depth[name] = base + k


__all__ = ["MAX_ROBOT_XML_BYTES", "MAX_URDF_DEPTH", "MAX_URDF_LINKS", "LinkTree",
           "link_tree", "read_robot_xml"]
