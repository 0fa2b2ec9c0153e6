"""Operator command services of a node: std_srvs SetBool / Trigger, logged and recorded.

:class:`OperatorCommands` creates ``~/<name>`` services whose handlers live in the core
(they return an object with ``success``, ``message`` and optionally ``changed``, e.g.
strip_model.channel_supervision.CommandResult, or a ``(success, message[, changed])``
tuple).  Every
answer is logged (info when done, warning when refused) and published as a
diagnostic_msgs/DiagnosticStatus on /strip/operator_commands (keys in
status_keys.Command), which the recorder writes and `strip-bag analyze` lists.  A handler
that raises answers success false with the error: a command never kills a node.
"""

from __future__ import annotations

from typing import Callable

from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from std_srvs.srv import SetBool, Trigger

from strip_ros_common import qos, topics
from strip_ros_common.status_keys import Command as Keys, command_status_name


def _answer(result) -> tuple[bool, str, bool]:
    if isinstance(result, tuple):  # (success, message) or (success, message, changed)
        success, message = result[0], result[1]
        return bool(success), str(message), bool(result[2] if len(result) > 2 else success)
    return (bool(result.success), str(result.message),
            bool(getattr(result, 'changed', result.success)))


class OperatorCommands:
    """The command services of one node (module docstring).  ``after(changed)`` runs
    after every answer (e.g. to publish diagnostics at once)."""

    def __init__(self, node, after: Callable[[bool], None] | None = None):
        self.node = node
        self.after = after
        self.count = 0
        self._pub = node.create_publisher(DiagnosticStatus, topics.OPERATOR_COMMANDS,
                                          qos.events(depth=20))

    def set_bool(self, name: str, handler: Callable[[bool], object]) -> None:
        """``~/name`` (std_srvs/SetBool) calling ``handler(data)``."""
        def serve(request, response):
            value = bool(request.data)
            return self._serve(name, f'{name}({str(value).lower()})',
                               lambda: handler(value), response)
        self.node.create_service(SetBool, f'~/{name}', serve)

    def trigger(self, name: str, handler: Callable[[], object]) -> None:
        """``~/name`` (std_srvs/Trigger) calling ``handler()``."""
        self.node.create_service(Trigger, f'~/{name}',
                                 lambda request, response: self._serve(name, name, handler,
                                                                       response))

    def _serve(self, name: str, call: str, handler, response):
        try:
            success, message, changed = _answer(handler())
        except Exception as exc:  # noqa: BLE001 - a command must not end the node
            success, message, changed = False, f'{type(exc).__name__}: {exc}', False
        response.success, response.message = success, message
        self.record(call, f'{self.node.get_fully_qualified_name()}/{name}', success, message,
                    changed)
        if self.after is not None:
            self.after(changed)
        return response

    def record(self, call: str, service: str, success: bool, message: str,
               changed: bool) -> None:
        """Log and publish one command's answer."""
        self.count += 1
        logger = self.node.get_logger()
        if success:
            logger.info(f'command {call}: {message}')
        else:
            logger.warning(f'command {call} refused: {message}')
        now = self.node.get_clock().now()
        self._pub.publish(DiagnosticStatus(
            level=DiagnosticStatus.OK if success else DiagnosticStatus.WARN,
            name=command_status_name(self.node.get_name()),
            hardware_id=self.node.get_fully_qualified_name(),
            message=f'{call}: {message}' if success else f'{call} refused: {message}',
            values=[KeyValue(key=Keys.COMMAND, value=call),
                    KeyValue(key=Keys.SERVICE, value=service),
                    KeyValue(key=Keys.SUCCESS, value=str(success).lower()),
                    KeyValue(key=Keys.CHANGED, value=str(changed).lower()),
                    KeyValue(key=Keys.LINE_TIME_S, value=f'{now.nanoseconds * 1e-9:.6f}')]))
