"""launch.conditions: whether an action is visited, from a launch file's values."""

from . import Condition
from .utilities import normalize_to_list_of_substitutions, perform_substitutions


class InvalidConditionExpressionError(Exception):
    def __init__(self, expression, substitutions, valid):
        super().__init__(
            f"invalid condition expression '{expression}' from [{', '.join(s.describe() for s in substitutions)}]; "
            f"expected one of {valid}"
        )


def evaluate_condition_expression(context, expression):
    """``true``/``1`` is True, ``false``/``0`` False (any case, stripped); anything else an error, as in launch."""
    text = perform_substitutions(context, expression).strip().lower()
    if text in ("true", "1"):
        return True
    if text in ("false", "0"):
        return False
    raise InvalidConditionExpressionError(text, expression, ["true", "1", "false", "0"])


class IfCondition(Condition):
    def __init__(self, predicate_expression):
        self.__expression = normalize_to_list_of_substitutions(predicate_expression)
        super().__init__(predicate=lambda context: evaluate_condition_expression(context, self.__expression))


class UnlessCondition(Condition):
    def __init__(self, predicate_expression):
        self.__expression = normalize_to_list_of_substitutions(predicate_expression)
        super().__init__(predicate=lambda context: not evaluate_condition_expression(context, self.__expression))


class LaunchConfigurationEquals(Condition):
    def __init__(self, launch_configuration_name, expected_value):
        self.__name = launch_configuration_name
        self.__expected = None if expected_value is None else normalize_to_list_of_substitutions(expected_value)
        super().__init__(predicate=self._equal)

    def _equal(self, context):
        expected = None if self.__expected is None else perform_substitutions(context, self.__expected)
        return context.launch_configurations.get(self.__name) == expected


class LaunchConfigurationNotEquals(LaunchConfigurationEquals):
    def _equal(self, context):
        return not super()._equal(context)


__all__ = [
    "IfCondition",
    "InvalidConditionExpressionError",
    "LaunchConfigurationEquals",
    "LaunchConfigurationNotEquals",
    "UnlessCondition",
    "evaluate_condition_expression",
]
