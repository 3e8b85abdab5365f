"""The replay's web page around meshcat's viewer: caption, legend, clock, labels.

:func:`replay_html` wraps the meshcat commands of :mod:`asdtrrt_ompl.outputs.replay` in one
self-contained page.  Besides the viewer the page shows

* a caption with the title, a colour legend (the arm, the traces, and the obstacles by
  class: :mod:`asdtrrt_ompl.model.scene_classes`) and the controls;
* a clock: the replay time, the duration and the task phase (free, carried, placing) at
  that time, and, when the plan recorded it, the moment of least clearance (value, body,
  obstacle), flagged while the replay is near it;
* the name and class of the obstacle under the mouse pointer;
* ``replay.html#t=SECONDS``: opens the replay paused at that time, clamped to
  [0, duration] (as is a time typed into the viewer's *time* box).
"""

from __future__ import annotations

import base64
import html
import json

from asdtrrt_ompl.model.scene_classes import CLASS_RGBA

#: Seconds either side of the least-clearance time during which the clock flags it.
CLEARANCE_WINDOW = 0.25

_PAGE = """<!DOCTYPE html>
<html>
<head>
<meta charset="utf-8">
<title>{title}</title>
<style>
body {{ margin: 0; }}
#meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}
.replay-box {{ position: absolute; font: 13px/1.35 sans-serif; color: #222;
  background: rgba(255,255,255,0.8); padding: 6px 9px; border-radius: 4px; }}
#replay-caption {{ left: 10px; top: 8px; max-width: 55vw; pointer-events: none; }}
#replay-caption span {{ display: inline-block; width: 10px; height: 10px;
  margin: 0 3px 0 8px; vertical-align: -1px; }}
#replay-clock {{ left: 10px; bottom: 10px; font-size: 15px; pointer-events: none; }}
#replay-clock .near {{ color: #c00000; font-weight: bold; }}
#replay-label {{ display: none; pointer-events: none; }}
</style>
</head>
<body>
<div id="meshcat-pane"></div>
<div id="replay-caption" class="replay-box"><b>{title}</b><br>{legend}<br>
Obstacles by class: {classes}<br>
Controls (top right): Animations &rsaquo; default &rsaquo; play / pause / <i>time</i> [s] to
scrub (or open <i>replay.html#t=8.5</i>); drag to orbit, scroll to zoom, right-drag to
pan; point at an obstacle for its name.</div>
<div id="replay-clock" class="replay-box"></div>
<div id="replay-label" class="replay-box"></div>
<script>
{viewer_js}
</script>
<script type="application/json" id="replay-commands">{commands}</script>
<script type="application/json" id="replay-info">{info}</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
var replayCommands = JSON.parse(document.getElementById("replay-commands").textContent);
for (var i = 0; i < replayCommands.length; i++) {{
  var raw = atob(replayCommands[i]);
  var bytes = new Uint8Array(raw.length);
  for (var k = 0; k < raw.length; k++) bytes[k] = raw.charCodeAt(k);
  viewer.handle_command_bytearray(bytes);
}}
var replayInfo = JSON.parse(document.getElementById("replay-info").textContent);
// The control panel open, so that Animations > default (play, time) is in sight.
viewer.gui.open();
function replayClamp(t) {{
  return Math.max(0, Math.min(replayInfo.duration, isFinite(t) ? t : 0));
}}
function replayPhase(t) {{
  for (var i = 0; i < replayInfo.phases.length; i++) {{
    var p = replayInfo.phases[i];
    if (t >= p[0] - 1e-9 && t <= p[1] + 1e-9) return p[2];
  }}
  return "";
}}
function replayClockText(t) {{
  var text = "t = " + t.toFixed(2) + " s of " + replayInfo.duration.toFixed(2) + " s";
  var phase = replayPhase(t);
  if (phase) text += " &middot; <b>" + phase + "</b>";
  var c = replayInfo.clearance;
  if (c) {{
    var near = Math.abs(t - c.time_s) <= {window};
    text += "<br><span class=\\"" + (near ? "near" : "") + "\\">" + (near ? "&#9664; " : "")
      + "least clearance " + c.text + " at t = " + c.time_s.toFixed(2) + " s</span>";
  }}
  return text;
}}
// replay.html#t=SECONDS opens the replay at that time (paused there, within the duration).
var replayAt = /[#&]t=([-+0-9.eE]+)/.exec(window.location.hash);
if (replayAt) {{
  var t0 = replayClamp(parseFloat(replayAt[1]));
  viewer.animator.play();
  viewer.animator.pause();
  viewer.animator.seek(t0);
  viewer.animator.display_progress(t0);
}}
var replayClock = document.getElementById("replay-clock");
function replayTick() {{
  var a = viewer.animator;
  var t = replayClamp(a.time);
  if (t !== a.time) a.display_progress(t);   // a typed time beyond the end reads the end
  replayClock.innerHTML = replayClockText(t);
}}
replayTick();
setInterval(replayTick, 100);
// The obstacle under the pointer: its name and class.
(function () {{
  var labelled = [];
  for (var name in replayInfo.labels) {{
    var node = viewer.scene_tree.find(["meshcat", "{root}", "scene", name]);
    if (!node || !node.object) continue;
    var label = replayInfo.labels[name];
    node.object.traverse(function (o) {{ o.userData.replayLabel = label; }});
    labelled.push(node.object);
  }}
  var box = document.getElementById("replay-label");
  var ray = new MeshCat.THREE.Raycaster();
  var pane = document.getElementById("meshcat-pane");
  pane.addEventListener("mousemove", function (event) {{
    var r = pane.getBoundingClientRect();
    var mouse = new MeshCat.THREE.Vector2(((event.clientX - r.left) / r.width) * 2 - 1,
                                          -((event.clientY - r.top) / r.height) * 2 + 1);
    ray.setFromCamera(mouse, viewer.camera);
    var hits = ray.intersectObjects(labelled, true);
    // The roadway's walls enclose everything: name them only when nothing else is hit.
    var hit = hits.find(function (h) {{ return h.object.userData.replayLabel &&
                                        !h.object.userData.replayLabel.shell; }}) || hits[0];
    if (!hit || !hit.object.userData.replayLabel) {{ box.style.display = "none"; return; }}
    box.textContent = hit.object.userData.replayLabel.text;
    box.style.left = (event.clientX + 14) + "px";
    box.style.top = (event.clientY + 10) + "px";
    box.style.display = "block";
  }});
}})();
</script>
</body>
</html>
"""


def _swatch(name: str, rgb_hex: str) -> str:
    return f'<span style="background:#{rgb_hex}"></span>{html.escape(name)}'


def class_hex(cls: str) -> str:
    """``RRGGBB`` of an obstacle class's colour."""
    r, g, b, _ = CLASS_RGBA[cls]
    return f"{round(255 * r):02x}{round(255 * g):02x}{round(255 * b):02x}"


def replay_html(commands: list[bytes], title: str, *, viewer_js: str, legend: list,
                info: dict, root: str) -> str:
    """The self-contained page running ``commands``.

    Parameters
    ----------
    legend : list of (name, 0xRRGGBB)
        The arm's and the traces' colours.
    info : dict
        ``duration`` [s], ``phases`` ``[[t0, t1, name], ...]``, ``labels`` ``{obstacle:
        {"text": ..., "shell": bool}}``, ``classes`` (the obstacle classes drawn, in legend
        order) and ``clearance`` (``{"time_s", "text"}`` or None).
    """
    encoded = json.dumps([base64.b64encode(c).decode("ascii") for c in commands])
    items = "".join(_swatch(name, f"{c:06x}") for name, c in legend)
    classes = "".join(_swatch(cls, class_hex(cls)) for cls in info["classes"])
    # JSON inside <script>: "</" is written "<\/" so no text can close the element.
    data = json.dumps({k: v for k, v in info.items() if k != "classes"}).replace("</", "<\\/")
    return _PAGE.format(title=html.escape(title), legend=items, classes=classes,
                        viewer_js=viewer_js, commands=encoded, info=data,
                        window=CLEARANCE_WINDOW, root=root)


__all__ = ["CLEARANCE_WINDOW", "class_hex", "replay_html"]
