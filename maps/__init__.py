"""The bundled maps. The wheel installs this folder as the package ``mailsim.maps``, where
:mod:`mailsim.world.bundled` finds its YAML files; see ``docs/maps.md``."""
