"""A launch file evaluated for mailsim: ``python -m _mailsim_launch LAUNCH.py``, in a process of its own.

mailsim writes one JSON object to stdin: ``args``, the launch arguments (``[[name, value], ...]``, as
``ros2 launch ... name:=value`` gives them) and ``workspace``, the packages mailsim found
(:data:`ament_index_python.packages.PACKAGES_ENV`). The launch file is included and visited as ``ros2 launch``
includes and visits it, with the simulated ``launch`` and ``launch_ros``; the answer is one JSON object on
stdout: ``nodes`` (what each ``launch_ros.actions.Node`` describes), ``logs`` (``LogInfo``'s lines), ``files``
(every launch file read), ``declared`` (the launch arguments declared), or ``error`` with ``where`` (the
launch file's ``file:line``, or None) when the launch file cannot be visited. What the launch file prints goes
to stderr. Plain Python (3.8 and later).
"""

import json
import os
import sys

_SIMULATED = os.path.dirname(os.path.abspath(__file__))


def main():
    request = json.load(sys.stdin)
    answer = os.fdopen(os.dup(1), "w", encoding="utf-8")
    os.dup2(2, 1)  # what the launch file prints, to stderr: stdout is the answer's
    sys.stdout = sys.stderr
    from ament_index_python.packages import PACKAGES_ENV

    os.environ[PACKAGES_ENV] = json.dumps(request["workspace"])
    try:
        result = describe(os.path.abspath(sys.argv[1]), [tuple(pair) for pair in request["args"]])
    except BaseException as exc:  # what the launch file raised, or what mailsim does not simulate
        result = {"error": _said(exc), "where": _where(exc)}
    json.dump(result, answer)
    answer.close()


def describe(path, args):
    from _mailsim_ros.unsupported import install

    install()
    import launch
    from launch.actions import IncludeLaunchDescription
    from launch.launch_description_sources import PythonLaunchDescriptionSource

    context = launch.LaunchContext(argv=[f"{name}:={value}" for name, value in args])
    context.declared = []
    _visit(IncludeLaunchDescription(PythonLaunchDescriptionSource(path), launch_arguments=args), context)
    return {
        "nodes": context.nodes,
        "logs": context.logs,
        "files": sorted(launch.LAUNCH_FILES),
        "declared": context.declared,
    }


def _visit(entity, context):
    """Visit ``entity`` and what it returns, each in a scope of locals of its own, as ros2 launch does."""
    import launch

    try:
        entities = entity.visit(context)
    except BaseException as exc:
        if getattr(exc, "where", None) is None:
            exc.where = launch.where(exc) or getattr(entity, "_where", None)
        raise
    if entities is None:
        return
    if isinstance(entities, launch.LaunchDescriptionEntity) or not isinstance(entities, (list, tuple)):
        error = TypeError(
            f"{type(entity).__name__} gave a {type(entities).__name__} to launch next; expected a list of actions "
            f"(return [{type(entities).__name__.lower()}])"
        )
        error.where = getattr(entity, "_where", None)
        raise error
    for item in entities:
        if not isinstance(item, launch.LaunchDescriptionEntity):
            error = TypeError(f"the launch description holds a {type(item).__name__}; expected an action")
            error.where = getattr(entity, "_where", None)
            raise error
        if type(item).__name__ == "DeclareLaunchArgument":
            context.declared.append(item.name)
        context._push_locals()
        _visit(item, context)
        context._pop_locals()


def _where(exc):
    if isinstance(exc, SyntaxError) and exc.filename:
        return f"{exc.filename}:{exc.lineno}"
    return getattr(exc, "where", None)


def _said(exc):
    """What went wrong, in a line: mailsim's and the simulated launch's own messages as they are, the launch
    file's exceptions with their type."""
    if isinstance(exc, SyntaxError):
        return f"syntax error: {exc.msg}"
    tb, inner = exc.__traceback__, None
    while tb is not None:
        inner = tb.tb_frame.f_code.co_filename
        tb = tb.tb_next
    text = exc.args[0] if isinstance(exc, KeyError) and exc.args else str(exc)
    ours = type(exc).__name__ in ("NotSimulated", "Unsupported") or (
        inner is not None and inner.startswith(_SIMULATED + os.sep) and not isinstance(exc, (NameError, AttributeError))
    )
    text = " ".join(str(text).split())
    return text if ours else f"{type(exc).__name__}: {text}"


if __name__ == "__main__":
    main()
