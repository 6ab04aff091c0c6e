"""roslib, as far as nodes use it: ``load_manifest`` (a no-op since catkin)."""


def load_manifest(package_name, *args, **kwds):
    """Nothing to load: mailsim's messages are always importable."""
    return
