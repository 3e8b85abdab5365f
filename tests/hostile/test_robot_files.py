"""Hostile robot files: a URDF whose tree is malformed or too large, an SRDF too large, a
collision geometry that cannot be used.  Each is refused in one line with exit status 2,
before anything walks the tree (a cycle once hung with memory growing past 1 GB) and before
Pinocchio reads the file (a chain of 10,000 links once ended in a segmentation fault), by
``check`` (the problem's robot section), ``check --robot-urdf`` and ``view`` (the
``robot_urdf`` summary.json names).
"""

from __future__ import annotations

import io
import json
import subprocess
import sys
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest
import yaml

from asdtrrt_ompl.cli.main import main
from asdtrrt_ompl.errors import MAX_MESSAGE_CHARS
from asdtrrt_ompl.model.geometry_checks import MAX_MESH_COORDINATE
from asdtrrt_ompl.problem.urdf_tree import MAX_ROBOT_XML_BYTES, MAX_URDF_DEPTH, MAX_URDF_LINKS

ROOT = Path(__file__).resolve().parents[2]
ROADWAY = ROOT / "problems" / "roadway.yaml"
HAND = (ROOT / "tests" / "data" / "hand_arm.urdf").read_text()
TCP_JOINT = '<parent link="gripper"/><child link="tcp"/>'


def _links(names) -> str:
    return "".join(f'<link name="{n}"/>' for n in names)


def _fixed(name: str, parent: str, child: str) -> str:
    return (f'<joint name="{name}" type="fixed"><parent link="{parent}"/>'
            f'<child link="{child}"/></joint>')


def _chain(n: int) -> str:
    """The hand arm with ``n`` fixed links hung between the gripper and the TCP."""
    names = [f"spacer{i}" for i in range(n)]
    joints = "".join(_fixed(f"spacer_mount{i}", "gripper" if i == 0 else names[i - 1],
                            names[i]) for i in range(n))
    return HAND.replace(TCP_JOINT, f'<parent link="{names[-1]}"/><child link="tcp"/>').replace(
        "</robot>", _links(names) + joints + "</robot>")


#: A malformed tree, and what its one line says.
TREES = {
    "a cycle above the TCP": (
        HAND.replace(TCP_JOINT, '<parent link="a"/><child link="tcp"/>').replace(
            "</robot>", _links("ab") + _fixed("ab", "a", "b") + _fixed("ba", "b", "a")
            + "</robot>"), "the joints form a cycle ('a' -> 'b' -> 'a')"),
    "a cycle of three away from the chain": (
        HAND.replace("</robot>", _links("xyz") + _fixed("xy", "x", "y") + _fixed("yz", "y", "z")
                     + _fixed("zx", "z", "x") + "</robot>"), "the joints form a cycle"),
    "a cycle through the root": (
        HAND.replace("</robot>", _fixed("back", "tcp", "world") + "</robot>"),
        "the joints form a cycle"),
    "a link with two parents": (
        HAND.replace("</robot>", _fixed("again", "base", "tcp") + "</robot>"),
        "link 'tcp' has two parents (joints 'tcp_mount' and 'again')"),
    "a joint to a missing link": (
        HAND.replace(TCP_JOINT, '<parent link="nowhere"/><child link="tcp"/>'),
        "joint 'tcp_mount': its parent 'nowhere' is not a link of the file"),
    "a joint without a child": (
        HAND.replace(TCP_JOINT, '<parent link="gripper"/>'), "joint 'tcp_mount' has no child"),
    "a joint from a link to itself": (
        HAND.replace("</robot>", '<link name="loop"/>' + _fixed("self", "loop", "loop")
                     + "</robot>"), "joint 'self' joins link 'loop' to itself"),
    "a link defined twice": (
        HAND.replace("</robot>", '<link name="tcp"/></robot>'), "link 'tcp' is defined twice"),
    "a joint defined twice": (
        HAND.replace("</robot>", '<link name="extra"/>' + _fixed("tcp_mount", "tcp", "extra")
                     + "</robot>"), "joint 'tcp_mount' is defined twice"),
    "a link without a name": (
        HAND.replace("</robot>", "<link/></robot>"), "has no name"),
    "two roots": (
        HAND.replace("</robot>", '<link name="stray"/></robot>'),
        "expected one root link, found 2 ('world', 'stray')"),
    "100,000 root links": (
        HAND.replace("</robot>", _links(f"r{i}" for i in range(100_000)) + "</robot>"),
        f"100010 links (at most {MAX_URDF_LINKS}"),
    "a chain of 10,000 fixed links": (_chain(10_000), f"at most {MAX_URDF_LINKS}"),
    "a chain deeper than the limit": (
        _chain(MAX_URDF_DEPTH), f"joints below the root (at most {MAX_URDF_DEPTH})"),
    "an origin that is not three numbers": (
        HAND.replace('<origin xyz="2.9 -2.0 1.0" rpy="0 0 0"/>', '<origin xyz="2.9 nan"/>'),
        "joint 'mount': <origin> xyz = '2.9 nan': expected three finite numbers"),
}


def _cli(argv) -> tuple[int, list[str]]:
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = main(argv)
    return code, err.getvalue().splitlines()


def _problem(tmp_path: Path, urdf_text: str | None = None, **robot) -> Path:
    """A roadway problem whose robot section names ``arm.urdf`` (written if given)."""
    data = yaml.safe_load(ROADWAY.read_text())
    data["scene"].pop("point_cloud")
    data["robot"] = {"urdf": "arm.urdf", "max_acceleration": [20, 20, 250, 20, 20, 20],
                     "payload_capacity": 800, **robot}
    if urdf_text is not None:
        (tmp_path / "arm.urdf").write_text(urdf_text)
    path = tmp_path / "p.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _refused(code: int, err: list[str], *expected: str) -> str:
    assert code == 2 and len(err) == 1, err
    line = err[0]
    assert len(line) < MAX_MESSAGE_CHARS + 20 and "[...]" not in line, line
    for text in expected:
        assert text in line, line
    return line


@pytest.mark.parametrize("case", sorted(TREES))
def test_a_malformed_urdf_tree_is_one_line_from_check(tmp_path, case):
    text, expected = TREES[case]
    path = _problem(tmp_path, text)
    _refused(*_cli(["check", str(path)]), f"{path}: robot.urdf: {tmp_path / 'arm.urdf'}: ",
             expected)


@pytest.mark.parametrize("case", ["a cycle above the TCP", "a link with two parents",
                                  "a chain of 10,000 fixed links", "100,000 root links"])
def test_a_malformed_urdf_tree_is_one_line_from_robot_urdf(tmp_path, case):
    text, expected = TREES[case]
    (tmp_path / "arm.urdf").write_text(text)
    _refused(*_cli(["check", str(ROADWAY), "--robot-urdf", str(tmp_path / "arm.urdf")]),
             "--robot-urdf: ", expected)


@pytest.mark.parametrize("case", ["a cycle above the TCP", "a chain of 10,000 fixed links"])
def test_view_refuses_the_summarys_malformed_urdf(tmp_path, case):
    text, expected = TREES[case]
    (tmp_path / "arm.urdf").write_text(text)
    plan = tmp_path / "plan"
    plan.mkdir()
    (plan / "summary.json").write_text(json.dumps({
        "problem": "roadway.yaml", "problem_path": str(ROADWAY),
        "robot_urdf": str(tmp_path / "arm.urdf")}))
    _refused(*_cli(["view", str(plan)]), "--robot-urdf: ", expected)


def test_pinocchio_never_reads_a_chain_of_ten_thousand_links(tmp_path):
    """The model layer checks the tree again before Pinocchio's reader (which recursed
    until the process ended with a segmentation fault): in a child process, to see one."""
    path = tmp_path / "arm.urdf"
    path.write_text(_chain(10_000))
    code = ("import sys; from pathlib import Path\n"
            "from asdtrrt_ompl.model.urdf_chain import load_chain\n"
            "try:\n    load_chain(Path(sys.argv[1]), ())\n"
            "except ValueError as exc:\n    print(exc)\n")
    done = subprocess.run([sys.executable, "-c", code, str(path)], capture_output=True,
                          text=True, timeout=120, cwd=ROOT)
    assert done.returncode == 0, done.stderr[-2000:]
    assert f"robot.urdf: {path}: 10010 links (at most {MAX_URDF_LINKS}" in done.stdout


def _sparse(path: Path, size: int) -> Path:
    with path.open("wb") as fh:             # no data written: the size alone is refused
        fh.truncate(size)
    return path


@pytest.mark.parametrize("size", [MAX_ROBOT_XML_BYTES + 1, 544 * 2**20])
def test_an_srdf_over_the_size_limit_is_refused_unread(tmp_path, size):
    _sparse(tmp_path / "arm.srdf", size)
    path = _problem(tmp_path, HAND, srdf="arm.srdf")
    _refused(*_cli(["check", str(path)]), f"{path}: robot.srdf: {tmp_path / 'arm.srdf'}: "
             f"file too large ({size} bytes; at most {MAX_ROBOT_XML_BYTES})")
    # Beside a --robot-urdf, and at the model layer (an SRDF grown after the check).
    (tmp_path / "arm.urdf").write_text(HAND)
    _refused(*_cli(["check", str(ROADWAY), "--robot-urdf", str(tmp_path / "arm.urdf")]),
             "--robot-urdf: the SRDF beside it: ", "file too large")
    from asdtrrt_ompl.model.urdf_bodies import srdf_disabled_links

    with pytest.raises(ValueError, match="robot.srdf: .*file too large"):
        srdf_disabled_links(tmp_path / "arm.srdf", set(), tmp_path / "arm.urdf")


def test_an_srdf_that_is_not_xml_is_refused_at_the_check(tmp_path):
    (tmp_path / "arm.srdf").write_text("<robot><disable_collisions")
    path = _problem(tmp_path, HAND, srdf="arm.srdf")
    _refused(*_cli(["check", str(path)]), f"{path}: robot.srdf: ", "not XML")


def test_a_urdf_over_the_size_limit_is_refused_unread(tmp_path):
    _sparse(tmp_path / "arm.urdf", 2**30)
    path = _problem(tmp_path)
    _refused(*_cli(["check", str(path)]), f"file too large ({2**30} bytes")


def _stl(vertices) -> str:
    facets = "".join("facet normal 0 0 1\n outer loop\n"
                     + "".join(f"  vertex {x} {y} {z}\n" for x, y, z in tri)
                     + " endloop\nendfacet\n" for tri in vertices)
    return f"solid m\n{facets}endsolid m\n"


GOOD = [((0, 0, 0), (0.1, 0, 0), (0, 0.1, 0)), ((0, 0, 0), (0.1, 0, 0), (0, 0, 0.1))]

#: A collision mesh that cannot be used, and what its one line says.
MESHES = {
    "a NaN vertex": ([GOOD[0], ((0, 0, 0), (0.1, 0, 0), (0, 0.1, "nan"))],
                     ("body 'gripper_0': mesh '", "gripper.stl': ", "vertices are not finite")),
    "an infinite vertex": ([GOOD[0], ((0, 0, 0), ("inf", 0, 0), (0, 0.1, 0))],
                           ("body 'gripper_0': mesh '", "vertices are not finite")),
    "a vertex far away": ([GOOD[0], ((0, 0, 0), (1e6, 0, 0), (0, 0.1, 0))],
                          ("body 'gripper_0': mesh '", "gripper.stl': a vertex 1e+06 m",
                           f"from its link's origin (at most {MAX_MESH_COORDINATE:g} m")),
    # assimp drops the degenerate triangle: no mesh is left to load.
    "all vertices in one point": ([((1, 1, 1),) * 3], ("gripper.stl",)),
}


@pytest.mark.parametrize("case", sorted(MESHES))
def test_an_unusable_collision_mesh_is_one_line_naming_it(tmp_path, case):
    """Once "in collision on every IK branch" (exit 1) for a NaN vertex; coal's own lines
    about the fit ("eigen: too many iterations ...") are not printed either."""
    triangles, expected = MESHES[case]
    (tmp_path / "gripper.stl").write_text(_stl(triangles))
    path = _problem(tmp_path, HAND.replace('<box size="0.4 0.2 0.2"/>',
                                           '<mesh filename="gripper.stl"/>'))
    _refused(*_cli(["check", str(path)]), "robot.urdf: ", *expected)


@pytest.mark.parametrize(("old", "new"), [
    ('radius="0.2"', 'radius="nan"'),
    ('<box size="0.4 0.2 0.2"/>', '<box size="0.4 inf 0.2"/>'),
    ('<origin xyz="0 0 0.14"/>', '<origin xyz="0 0 nan"/>'),
])
def test_a_collision_element_that_cannot_be_read_is_refused_not_dropped(tmp_path, old, new):
    """urdfdom drops such an element with a line on stderr: the arm would plan without it."""
    assert old in HAND
    path = _problem(tmp_path, HAND.replace(old, new, 1))
    _refused(*_cli(["check", str(path)]), "robot.urdf: ", "<collision> elements cannot be read")


@pytest.mark.parametrize("case", ["a cycle above the TCP", "a chain of 10,000 fixed links"])
def test_bench_refuses_a_malformed_robot_urdf_before_any_run(tmp_path, case):
    text, expected = TREES[case]
    (tmp_path / "arm.urdf").write_text(text)
    out = tmp_path / "bench"
    _refused(*_cli(["bench", str(ROADWAY), "--quick", "--robot-urdf", str(tmp_path / "arm.urdf"),
                    "--out", str(out)]), "--robot-urdf: ", expected)
    assert not out.exists()
