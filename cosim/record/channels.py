"""The recorder's channels: the SDK's typed ones, raw ones for pre-encoded messages (the
JSON state, the protobuf poses), and live tees."""

from __future__ import annotations

from typing import Any, Callable

import foxglove
from cosim.record import topics
from cosim.record.live import LiveView

#: The state channel's schema as the SDK wants it (its name is the JSON schema's title).
STATE_SCHEMA = foxglove.Schema(name=topics.STATE_SCHEMA_NAME, encoding="jsonschema",
                               data=topics.dumps(topics.STATE_SCHEMA).encode("utf-8"))


def _raw_channel(topic: str, encoding: str, schema: foxglove.Schema,
                 context: foxglove.Context) -> Any:  # noqa: ANN401 - SDK channel
    """A channel of ``context`` whose ``log`` takes encoded bytes and ``log_time``.

    ``foxglove.Channel`` keeps every channel it makes in a module-level registry for
    ``foxglove.log``, which never looks at other contexts: a sweep making thousands of
    recorders in one process would keep every one of them (about 10 kB per run). The
    context's own factory makes the same channel without the registry.
    """
    create = getattr(context, "_create_channel", None)
    if create is None:  # an SDK without it: the public class, registry and all
        return foxglove.Channel(topic, message_encoding=encoding, schema=schema, context=context).base
    return create(topic, message_encoding=encoding, schema=schema)


def json_channel(topic: str, *, context: foxglove.Context) -> Any:  # noqa: ANN401 - SDK channel
    """A JSON state channel of ``context``; its ``log`` takes bytes and ``log_time``."""
    return _raw_channel(topic, "json", STATE_SCHEMA, context)


def protobuf_channel(message: type) -> Callable[..., Any]:
    """A factory ``make(topic, context=...)`` of channels for one of the SDK's message types
    whose ``log`` takes the message already encoded (:mod:`cosim.record.wire`).

    The schema is the SDK's own (``message.get_schema()``), the one its typed channel of
    that message writes, so the file's schema and channel records are the same.
    """
    schema = message.get_schema()  # type: ignore[attr-defined]  # every foxglove.messages class has it

    def make(topic: str, *, context: foxglove.Context) -> Any:  # noqa: ANN401 - SDK channel
        return _raw_channel(topic, "protobuf", schema, context)

    return make


def open_channel(make: Callable[..., Any], topic: str, context: foxglove.Context,
                 live: LiveView | None) -> Any:  # noqa: ANN401 - the SDK's channel classes
    """A channel of ``topic`` made by ``make(topic, context=...)``: the file's, or with a live
    view one that logs to the file and to the view (:class:`cosim.record.live.TeeChannel`)."""
    channel = make(topic, context=context)
    if live is None:
        return channel
    return live.tee(topic, channel, make(topic, context=live.context))
