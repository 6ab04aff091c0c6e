"""Pictures of maps and episodes. Rendering reads finished data; it never runs inside the sim loop.

- :func:`draw_map`: the floor with office ids (``mailsim render``).
- :func:`render_gif`: a top-down replay of an episode, with the belief over offices beside it.
- :func:`render_png`: one picture of a whole episode: path, colours measured, deliveries, confidence.

:class:`Replay` draws single frames (:meth:`Replay.frame_at`) for tests and notebooks.
"""

from mailsim.render.mapimage import MapView, draw_map
from mailsim.render.replay import Replay, render_gif
from mailsim.render.summary import Summary, render_png
from mailsim.render.timeline import Timeline, frame_times

__all__ = ["MapView", "Replay", "Summary", "Timeline", "draw_map", "frame_times", "render_gif", "render_png"]
