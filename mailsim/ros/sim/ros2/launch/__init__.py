"""launch, simulated by mailsim: what a Python launch file describes, recorded rather than launched.

A launch file's ``generate_launch_description()`` builds a :class:`LaunchDescription` of actions and
substitutions, as with ROS 2 Jazzy's ``launch``. mailsim visits it as ``ros2 launch`` does (each entity's
``visit`` in a :class:`LaunchContext` returns the entities to visit next, with the launch configurations and
locals of its scope), but the only action that starts anything, ``launch_ros.actions.Node``, records the node
process it describes in the context (:attr:`LaunchContext.nodes`): mailsim starts the processes itself.

What is not simulated (processes other than nodes, events and their handlers, timers) is there by name:
making one is allowed, visiting it stops with :class:`NotSimulated`, naming the launch file's line that made it.
Plain Python (3.8 and later), standard library only.
"""

import sys

LAUNCH_FILES = set()
"""The launch files being evaluated (the one given and those it includes), where entities are placed."""


def where(exc=None):
    """``file:line`` of the innermost frame in a launch file: of ``exc``'s traceback, or of the caller's stack."""
    found = None
    if exc is not None:
        tb = exc.__traceback__
        while tb is not None:
            if tb.tb_frame.f_code.co_filename in LAUNCH_FILES:
                found = f"{tb.tb_frame.f_code.co_filename}:{tb.tb_lineno}"
            tb = tb.tb_next
        return found
    frame = sys._getframe(1)
    while frame is not None:
        if frame.f_code.co_filename in LAUNCH_FILES:
            return f"{frame.f_code.co_filename}:{frame.f_lineno}"
        frame = frame.f_back
    return None


class NotSimulated(Exception):
    """A launch file's entity that mailsim does not simulate: ``where`` it was made, ``what`` it is."""

    def __init__(self, what, where=None, instead=None):
        self.what, self.where = what, where
        said = instead or "mailsim starts the launch_ros.actions.Node actions of a launch file"
        super().__init__(f"{what} is not simulated by mailsim ({said})")


class LaunchDescriptionEntity:
    """Anything a launch description holds."""

    def __init__(self):
        self._where = where()

    def visit(self, context):
        """What to visit next (None for nothing)."""

    def describe(self):
        return f"{type(self).__name__}()"


class Substitution:
    """Part of a value that is worked out when the launch file is visited (:meth:`perform`)."""

    def perform(self, context):
        raise NotImplementedError()

    def describe(self):
        return f"{type(self).__name__}()"

    def __repr__(self):
        return self.describe()


class Condition:
    """Whether an action is visited: ``predicate(context)``."""

    def __init__(self, *, predicate=None):
        self._predicate = predicate

    def evaluate(self, context):
        return bool(self._predicate(context)) if self._predicate is not None else True

    def describe(self):
        return f"{type(self).__name__}()"


class Action(LaunchDescriptionEntity):
    """An action of a launch description, visited (its :meth:`execute`) when its ``condition`` holds."""

    def __init__(self, *, condition=None):
        super().__init__()
        self.__condition = condition

    @property
    def condition(self):
        return self.__condition

    def visit(self, context):
        if self.__condition is None or self.__condition.evaluate(context):
            return self.execute(context)
        return None

    def execute(self, context):
        return None


class _Locals:
    def __init__(self, values):
        self.__dict__.update(values)

    def __getattr__(self, name):
        raise AttributeError(f"context.locals has no {name!r}")


class LaunchContext:
    """What the visit of a launch description knows: its launch configurations and locals, scoped as
    ``ros2 launch`` scopes them, and the node processes recorded so far."""

    def __init__(self, *, argv=None, noninteractive=False):
        self.__argv = list(argv) if argv is not None else []
        self.__noninteractive = noninteractive
        self.__configurations = {}
        self.__configurations_stack = []
        self.__locals = {}
        self.__locals_stack = []
        self.nodes = []
        """the node processes the launch describes, as mailsim starts them"""
        self.logs = []
        """what the launch itself logged (``LogInfo``): (logger, message)"""

    @property
    def argv(self):
        return self.__argv

    @property
    def noninteractive(self):
        return self.__noninteractive

    @property
    def launch_configurations(self):
        return self.__configurations

    def _push_launch_configurations(self):
        self.__configurations_stack.append(dict(self.__configurations))

    def _pop_launch_configurations(self):
        if not self.__configurations_stack:
            raise RuntimeError("launch_configurations stack unexpectedly empty")
        self.__configurations = self.__configurations_stack.pop()

    def _reset_launch_configurations(self, keep=None):
        self.__configurations = dict(keep or {})

    def _push_locals(self):
        self.__locals_stack.append(dict(self.__locals))

    def _pop_locals(self):
        self.__locals = self.__locals_stack.pop()

    def extend_locals(self, new_locals):
        self.__locals.update(new_locals)

    def get_locals_as_dict(self):
        return dict(self.__locals)

    @property
    def locals(self):
        return _Locals(self.__locals)

    def perform_substitution(self, substitution):
        return substitution.perform(self)


class LaunchDescription(LaunchDescriptionEntity):
    """The entities of a launch file (its actions), visited in order."""

    def __init__(self, initial_entities=None, *, deprecated_reason=None):
        super().__init__()
        self.__entities = list(initial_entities) if initial_entities is not None else []
        self.__deprecated_reason = deprecated_reason

    @property
    def entities(self):
        return self.__entities

    @property
    def deprecated(self):
        return self.__deprecated_reason is not None

    @property
    def deprecated_reason(self):
        return self.__deprecated_reason

    def add_entity(self, entity):
        self.__entities.append(entity)

    def add_action(self, action):
        self.add_entity(action)

    def visit(self, context):
        return self.__entities

    def get_launch_arguments(self, conditional_inclusion=False):
        """The ``DeclareLaunchArgument`` actions of the description, outside conditions and includes."""
        from .actions import DeclareLaunchArgument, GroupAction

        found = []

        def walk(entities, conditional):
            for entity in entities:
                inside = conditional or getattr(entity, "condition", None) is not None
                if isinstance(entity, DeclareLaunchArgument):
                    entity._conditionally_included = inside
                    found.append(entity)
                elif isinstance(entity, GroupAction):
                    walk(entity.get_sub_entities(), inside)
                elif isinstance(entity, LaunchDescription):
                    walk(entity.entities, inside)

        walk(self.__entities, conditional_inclusion)
        return found

    def describe(self):
        return f"LaunchDescription({len(self.__entities)} entities)"


class LaunchDescriptionSource:
    """Where a launch description comes from (see :mod:`launch.launch_description_sources`)."""

    def __init__(self, launch_description=None, location="<string>", method="interpreted"):
        self._launch_description = launch_description
        self._location = location
        self._method = method

    @property
    def location(self):
        return self._location

    def get_launch_description(self, context):
        return self._launch_description


class InvalidLaunchFileError(Exception):
    pass


def unsimulated(kind, qualified, instead=None):
    """A class of ``kind`` (an Action, a Substitution, a LaunchDescriptionSource) by the name ``qualified``
    (``launch.actions.ExecuteProcess``) that mailsim does not simulate: a launch file may make one, and one that
    is visited (or performed, or loaded) stops with :class:`NotSimulated`, naming where it was made."""
    module, _, name = qualified.rpartition(".")

    def __init__(self, *args, condition=None, **kwargs):
        if issubclass(kind, Action):
            Action.__init__(self, condition=condition)
        self._where = where()

    def refuse(self, context):
        raise NotSimulated(qualified, self._where, instead)

    methods = {"__init__": __init__, "__module__": module, "__qualname__": name}
    methods.update({"execute": refuse} if issubclass(kind, Action) else {})
    methods.update({"perform": refuse} if issubclass(kind, Substitution) else {})
    methods.update({"get_launch_description": refuse} if issubclass(kind, LaunchDescriptionSource) else {})
    return type(name, (kind,), methods)


SomeSubstitutionsType = (str, Substitution, list, tuple)
SomeSubstitutionsType_types_tuple = (str, Substitution)
SomeEntitiesType = LaunchDescriptionEntity
SomeEntitiesType_types_tuple = (LaunchDescriptionEntity,)


class LaunchService:
    """Not simulated: mailsim launches the description a launch file's ``generate_launch_description`` returns."""

    def __init__(self, *args, **kwargs):
        raise NotSimulated("launch.LaunchService", where(), "mailsim launches what generate_launch_description returns")


from . import actions, conditions, launch_description_sources, substitutions, utilities  # noqa: E402

__all__ = [
    "Action",
    "Condition",
    "InvalidLaunchFileError",
    "LaunchContext",
    "LaunchDescription",
    "LaunchDescriptionEntity",
    "LaunchDescriptionSource",
    "LaunchService",
    "SomeEntitiesType",
    "SomeEntitiesType_types_tuple",
    "SomeSubstitutionsType",
    "SomeSubstitutionsType_types_tuple",
    "Substitution",
    "actions",
    "conditions",
    "launch_description_sources",
    "substitutions",
    "utilities",
]
