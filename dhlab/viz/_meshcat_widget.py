"""meshcat's viewer inside a notebook widget: the commands travel over the Jupyter comm channel.

Why a widget and not a server port: on a JupyterHub, on Binder, in VS Code or Colab the
browser reaches the kernel only through the Jupyter server, and the one channel that the
server already carries to the browser is the kernel's comm channel (the one ipywidgets use).
So no port is opened and no proxy is needed; a path prefix (``/user/<name>/``) does not matter.

- :class:`CommWindow` stands in for meshcat-python's ``ViewerWindow``: ``meshcat.Visualizer``
  calls its :meth:`~CommWindow.send` with the same command objects (``SetObject``,
  ``SetTransform``, ``SetProperty``, ``Delete``, ``SetAnimation``) that it would send over
  ZeroMQ. Each command is encoded once with msgpack, as meshcat's websocket bridge forwards
  it, recorded in a scene tree, and sent to the browser as a binary buffer.
- :class:`MeshcatWidget` is an `anywidget <https://anywidget.dev>`_ that loads meshcat's own
  viewer bundle (``meshcat/viewer/dist/main.min.js``, shipped with meshcat-python) and hands
  every buffer to the viewer's ``handle_command_bytearray``, as meshcat's own page does with
  its websocket messages.
- A newly displayed view asks for the scene (``{"type": "ready", "id": ...}``) and is sent
  every recorded command (addressed to it alone), so a view shown after the scene was built,
  or shown twice, is complete.
- :meth:`CommWindow.get_scene` writes the recorded scene as a self-contained page (for
  ``View.save_html`` and the static fallback).

Nothing here is imported by ``import dhlab``; anywidget and meshcat load with the first View.
"""

from __future__ import annotations

import base64
import contextlib
import functools
import hashlib
from pathlib import Path

__all__ = ["CommWindow", "widget_class", "new_widget", "visualizer", "viewer_bundle", "scene_page"]


@functools.lru_cache(maxsize=1)
def viewer_bundle() -> tuple[str, str]:
    """meshcat's viewer JavaScript bundle (text) and a short hash of it (to load it once per page)."""
    import meshcat

    path = Path(meshcat.__file__).resolve().parent / "viewer" / "dist" / "main.min.js"
    if not path.is_file():
        raise FileNotFoundError(
            f"meshcat's viewer bundle is missing: {path}; reinstall meshcat (pip install --force-reinstall meshcat)"
        )
    text = path.read_text(encoding="utf-8")
    return text, hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


def scene_page(commands) -> str:
    """A self-contained HTML page that replays msgpack-encoded meshcat commands (bytes).

    The viewer bundle is inlined and each command is decoded by the viewer's own
    ``handle_command_bytearray``, so the page works offline (about 1 MB).
    """
    js, _ = viewer_bundle()
    js = js.replace("</script", "<\\/script")  # the bundle sits inside a <script> element
    data = ",\n".join(f'"{base64.b64encode(c).decode("ascii")}"' for c in commands)
    return f"""<!DOCTYPE html>
<html>
<head><meta charset="utf-8"><title>dhlab meshcat scene</title>
<style>body {{ margin: 0; }} #meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}</style>
</head>
<body>
<div id="meshcat-pane"></div>
<script>{js}</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
[{data}].forEach(function (b64) {{
  var raw = atob(b64), bytes = new Uint8Array(raw.length);
  for (var k = 0; k < raw.length; k++) bytes[k] = raw.charCodeAt(k);
  viewer.handle_command_bytearray(bytes);
}});
</script>
</body>
</html>
"""


class _Node(dict):
    """One node of the recorded scene: its children (dict items) and its latest commands."""

    __slots__ = ("object", "transform", "properties", "animation")

    def __init__(self):
        super().__init__()
        self.object = self.transform = self.animation = None
        self.properties = {}  # property name -> encoded command (the latest value wins)


def _walk(node):
    yield node
    for child in node.values():
        yield from _walk(child)


class CommWindow:
    """A meshcat "window" that sends commands over a widget's comm instead of ZeroMQ.

    Parameters
    ----------
    widget : MeshcatWidget or None
        Where the commands go (None: record only, e.g. in a test).
    """

    web_url = None  # there is no server

    def __init__(self, widget=None):
        import umsgpack

        self._pack = umsgpack.packb
        self.widget = widget
        self.tree = _Node()
        self._pending = None  # a list while batching
        if widget is not None:
            widget.on_msg(self._on_msg)

    # --------------------------------------------------------------- sending
    def send(self, command):
        """Record one meshcat command and forward it to the browser (meshcat's ``send``)."""
        cmd = command.lower()
        data = self._pack(cmd)
        if self._record(cmd, data):
            if self._pending is not None:
                self._pending.append(data)
            else:
                self._forward([data])

    @contextlib.contextmanager
    def batch(self):
        """Send every command of the block in one comm message (one ``View.show`` = one message)."""
        if self._pending is not None:  # already batching: the outer block sends
            yield self
            return
        self._pending = []
        try:
            yield self
        finally:
            pending, self._pending = self._pending, None
            if pending:
                self._forward(pending)

    def _forward(self, buffers, to=None):
        """Send encoded commands to every view of the widget (or to the one view ``to``)."""
        if self.widget is not None:
            msg = {"type": "commands"} if to is None else {"type": "commands", "to": str(to)}
            self.widget.send(msg, buffers=buffers)

    def _record(self, cmd, data) -> bool:
        """Keep the latest command per node and kind; False when it changes nothing (same object)."""
        kind = cmd["type"]
        path = [p for p in cmd.get("path", "").split("/") if p]
        if kind == "delete":
            if path:
                self._find(path[:-1]).pop(path[-1], None)
            else:
                self.tree = _Node()
            return True
        node = self._find(path)
        if kind == "set_object":
            if node.object == data:
                return False
            node.object, node.properties = data, {}
        elif kind == "set_transform":
            node.transform = data
        elif kind == "set_property":
            node.properties[cmd["property"]] = data
        elif kind == "set_animation":
            node.animation = data
        return True

    def _find(self, path):
        node = self.tree
        for part in path:
            node = node.setdefault(part, _Node())
        return node

    # ------------------------------------------------------------- the scene
    def commands(self) -> list[bytes]:
        """Every recorded command, parents before children, in the order that rebuilds the scene."""
        out = []
        for node in _walk(self.tree):
            if node.object is not None:
                out.append(node.object)
            out.extend(node.properties.values())
            if node.transform is not None:
                out.append(node.transform)
            if node.animation is not None:
                out.append(node.animation)
        return out

    def get_scene(self) -> str:
        """The scene as a self-contained HTML page (what meshcat's server returns for ``get_scene``)."""
        return scene_page(self.commands())

    def _on_msg(self, _widget, content, _buffers):
        if isinstance(content, dict) and content.get("type") == "ready":
            self._forward(self.commands(), to=content.get("id"))

    def url(self):
        return None


_ESM = r"""
// dhlab: meshcat's viewer in a widget; commands arrive as msgpack buffers over the comm.
const LOADED = (globalThis.__dhlabMeshCat = globalThis.__dhlabMeshCat || {});

function loadMeshCat(model) {
  const key = model.get("_bundle_hash");
  if (!LOADED[key]) {
    LOADED[key] = new Promise((resolve, reject) => {
      // meshcat's bundle is UMD: hide AMD/CommonJS loaders so that it defines self.MeshCat
      const code = "(function (define, module, exports) {\n" + model.get("_bundle") + "\n})();\n";
      const url = URL.createObjectURL(new Blob([code], { type: "text/javascript" }));
      const script = document.createElement("script");
      script.src = url;
      script.onload = () => { URL.revokeObjectURL(url); resolve(globalThis.MeshCat); };
      script.onerror = (e) => reject(new Error("dhlab: could not load meshcat's viewer: " + e));
      document.head.appendChild(script);
    });
  }
  return LOADED[key];
}

function asBytes(b) {
  if (b instanceof ArrayBuffer) return new Uint8Array(b.slice(0));
  return new Uint8Array(b.buffer, b.byteOffset, b.byteLength).slice();
}

async function render({ model, el }) {
  const MeshCat = await loadMeshCat(model);
  // a box of our own: ipywidgets writes its Layout into el's style (and clears a height set there)
  const box = document.createElement("div");
  box.className = "dhlab-meshcat";
  Object.assign(box.style, { position: "relative", width: "100%", overflow: "hidden",
                             height: model.get("height") + "px" });
  const pane = document.createElement("div");
  pane.className = "dhlab-meshcat-pane";
  Object.assign(pane.style, { width: "100%", height: "100%" });
  box.appendChild(pane);
  el.appendChild(box);
  const previousOnload = window.onload;
  const viewer = new MeshCat.Viewer(pane);
  window.onload = previousOnload;  // the viewer sets window.onload; give the page its own back
  // meshcat sizes its canvas to the window's height when no size is given (it expects a page
  // of its own), on window resize events among others: make its default the pane's size
  const setSize = viewer.set_3d_pane_size.bind(viewer);
  viewer.set_3d_pane_size = (w, h) => {
    w = w === undefined ? pane.clientWidth || box.clientWidth : w;
    h = h === undefined ? pane.clientHeight || model.get("height") : h;
    if (w > 0 && h > 0) setSize(w, h);
  };
  const fit = () => viewer.set_3d_pane_size();
  const observer = new ResizeObserver(fit);
  observer.observe(box);
  const id = Math.random().toString(36).slice(2);
  let received = 0;  // shown as data-commands, so that a test can tell when the scene arrived
  const onMessage = (msg, buffers) => {
    if (!msg || msg.type !== "commands" || (msg.to && msg.to !== id)) return;
    for (const b of buffers || []) viewer.handle_command_bytearray(asBytes(b));
    received += (buffers || []).length;
    box.dataset.commands = String(received);
  };
  const onHeight = () => { box.style.height = model.get("height") + "px"; fit(); };
  model.on("msg:custom", onMessage);
  model.on("change:height", onHeight);
  model.send({ type: "ready", id });  // the kernel answers this view with the whole scene
  return () => {
    model.off("msg:custom", onMessage);
    model.off("change:height", onHeight);
    observer.disconnect();
    viewer.animate = () => {};  // ends its requestAnimationFrame loop
    viewer.renderer.dispose();
    viewer.renderer.forceContextLoss();
  };
}

export default { render };
"""


_WIDGET_CLASS = None


def widget_class():
    """The anywidget class, made on first use (anywidget is imported only when a View needs it)."""
    global _WIDGET_CLASS
    if _WIDGET_CLASS is not None:
        return _WIDGET_CLASS
    import anywidget
    import traitlets

    class MeshcatWidget(anywidget.AnyWidget):
        """meshcat's viewer as a widget; Python sends it meshcat commands over the comm."""

        _esm = _ESM
        _bundle = traitlets.Unicode("").tag(sync=True)
        _bundle_hash = traitlets.Unicode("").tag(sync=True)
        height = traitlets.Int(420).tag(sync=True)

        def _repr_mimebundle_(self, **kwargs):
            bundle = super()._repr_mimebundle_(**kwargs)
            data = bundle[0] if isinstance(bundle, tuple) else bundle
            # for pages with no kernel (nbviewer, GitHub): a line of text instead of a dead widget
            data["text/html"] = NO_KERNEL_HTML
            return bundle

    _WIDGET_CLASS = MeshcatWidget
    return MeshcatWidget


NO_KERNEL_HTML = (
    "<p><i>dhlab 3D view: live in Jupyter with a running kernel. For a page that works "
    "without one, use <code>view.save_html(path)</code> or "
    '<code>dhlab.viz.configure(mode="static")</code>.</i></p>'
)


def new_widget(height=420):
    """A new meshcat widget carrying meshcat's viewer bundle."""
    js, digest = viewer_bundle()
    return widget_class()(_bundle=js, _bundle_hash=digest, height=int(height))


def visualizer(height=420):
    """A meshcat ``Visualizer`` whose commands go to a new widget; returns (visualizer, widget)."""
    import meshcat

    widget = new_widget(height)
    return meshcat.Visualizer(window=CommWindow(widget)), widget
