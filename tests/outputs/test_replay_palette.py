"""The replay's palette: no two colours alike, none of the legend's like an obstacle
class's, and the least-clearance marker drawn over every body."""

from __future__ import annotations

import base64
import itertools
import json
import re

import numpy as np
import pytest

from asdtrrt_ompl.model.scene_classes import CLASS_RGBA
from asdtrrt_ompl.outputs.replay import COLORS, ON_TOP, _legend, replay_page_html

#: Smallest CIELAB distance (CIE76 ΔE) between two colours a reader must tell apart:
#: about 2.3 is just noticeable, above 20 two colours read as different colours.
DISTINCT = 20.0


def _lab(rgb: int) -> np.ndarray:
    """CIELAB (D65) of 0xRRGGBB."""
    c = np.array([rgb >> 16 & 255, rgb >> 8 & 255, rgb & 255]) / 255.0
    c = np.where(c > 0.04045, ((c + 0.055) / 1.055) ** 2.4, c / 12.92)
    xyz = np.array([[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722],
                    [0.0193, 0.1192, 0.9505]]) @ c / np.array([0.95047, 1.0, 1.08883])
    f = np.where(xyz > 0.008856, np.cbrt(xyz), 7.787 * xyz + 16 / 116)
    return np.array([116 * f[1] - 16, 500 * (f[0] - f[1]), 200 * (f[1] - f[2])])


def _class_colours() -> dict[str, int]:
    """The obstacle classes' colours; "pipe to install" is the pipe itself (drawn in the
    pipe's colour, never as an obstacle)."""
    return {name: (round(255 * r) << 16) | (round(255 * g) << 8) | round(255 * b)
            for name, (r, g, b, _) in CLASS_RGBA.items() if name != "pipe to install"}


def test_no_two_palette_colours_are_the_same():
    assert len(set(COLORS.values())) == len(COLORS)


def test_the_legend_colours_differ_from_each_other_and_from_every_class():
    legend = dict(_legend({"time_s": 0.0}))
    assert {"gripper", "least clearance", "pipe end A", "pipe end B"} <= set(legend)
    named = {**legend, **_class_colours()}
    for (a, ca), (b, cb) in itertools.combinations(named.items(), 2):
        if a in legend or b in legend:
            assert np.linalg.norm(_lab(ca) - _lab(cb)) > DISTINCT, (a, b)


def test_the_old_clashes_are_gone():
    assert COLORS["gripper"] != COLORS["least_clearance"]
    assert np.linalg.norm(_lab(COLORS["pipe_end_a"]) - _lab(_class_colours()["pipes"])) \
        > DISTINCT


@pytest.fixture(scope="module")
def marked_commands(roadway_world):
    import umsgpack

    w = roadway_world
    q = np.array([w.q("a1"), w.q("c1"), w.q("a2")])
    page = replay_page_html(w.robot, w.scene, [0.0, 0.1, 0.2], q, [False, True, True],
                            title="palette",
                            clearance={"time_s": 0.2, "body": "pipe", "obstacle": "drill_mast",
                                       "value_m": 0.01})
    payload = re.search(r'<script type="application/json" id="replay-commands">(.*?)'
                        r'</script>', page, re.S).group(1)
    return [umsgpack.unpackb(base64.b64decode(c)) for c in json.loads(payload)], page


def test_the_marker_is_drawn_on_top_in_its_own_colour(marked_commands):
    commands, page = marked_commands
    marker = {c["path"]: c["object"] for c in commands if c["type"] == "set_object"
              and c["path"].startswith("/meshcat/replay/least_clearance/")}
    assert set(marker) >= {"/meshcat/replay/least_clearance/segment",
                           "/meshcat/replay/least_clearance/point_0",
                           "/meshcat/replay/least_clearance/point_1"}
    for path, obj in marker.items():
        assert obj["object"]["renderOrder"] == ON_TOP, path
        (material,) = obj["materials"]
        assert material["depthTest"] is False and material["transparent"] is True, path
        assert material["color"] == COLORS["least_clearance"], path
    # Nothing else is drawn after it or without the depth test.
    others = [c["object"] for c in commands if c["type"] == "set_object"
              and not c["path"].startswith("/meshcat/replay/least_clearance/")]
    assert all(o["object"].get("renderOrder", 0) < ON_TOP for o in others)
    assert all(m.get("depthTest", True) for o in others for m in o.get("materials", []))
    swatch = f'<span style="background:#{COLORS["least_clearance"]:06x}"></span>least clearance'
    assert swatch in page
