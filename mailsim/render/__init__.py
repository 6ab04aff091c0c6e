"""Pictures of maps and episodes. Rendering reads finished data; it never runs inside the sim loop."""
