"""The live view: a run served to Foxglove over its WebSocket protocol while it flies.

The recorder writes its MCAP file through one :class:`foxglove.Context`; a live view has a
second context, bound to a :func:`foxglove.start_server` WebSocket server, and the recorder
logs every message on both (:class:`TeeChannel`). Two contexts rather than one because a
client that subscribes late must be sent the latest ``/scene``, ``/plan``, ``/uavs`` and
``/map`` again (Foxglove's protocol has no latched topics): re-sent on a context shared with
the file, they would be written into the log twice.

The server advertises :attr:`foxglove.Capability.Time` and broadcasts the simulated time, so
Foxglove's clock follows the simulation; :meth:`LiveView.pace` holds the run to ``speed`` x
real time (``speed=None`` runs unpaced).
"""

from __future__ import annotations

import threading
import time
from typing import Any, Callable, Protocol

from foxglove.websocket import Capability, ChannelView, Client, ServerListener

import foxglove
from cosim.errors import InputError

#: The WebSocket subprotocol the Foxglove SDK's server speaks. A client offering only the
#: older ``foxglove.websocket.v1`` (early Foxglove Studio releases) is refused at the handshake.
SUBPROTOCOL = "foxglove.sdk.v1"

#: Topics whose latest message is sent again to a client that subscribes after it was logged:
#: the static and slowly changing ones, each message of which carries its complete set.
LATCHED_TOPICS = frozenset({"/scene", "/plan", "/uavs", "/map"})

DEFAULT_PORT = 8765


class _Channel(Protocol):
    def log(self, msg: Any, *, log_time: int | None = None) -> None: ...  # noqa: ANN401 - SDK messages


class LiveView(ServerListener):
    """A Foxglove WebSocket server fed by a run, paced against the wall clock.

    Parameters
    ----------
    port : int
        TCP port to listen on (0: any free port; see :attr:`port`).
    speed : float or None
        Simulated seconds per wall-clock second (1: real time); ``None`` runs unpaced.
    host : str
        Address to bind; the loopback address by default, so nothing is served beyond
        this machine unless asked.
    name : str
        The server's name shown in Foxglove.
    clock : callable
        The wall clock, seconds (``time.monotonic``); a test's fake clock.
    sleep : callable
        How to wait, seconds (``time.sleep``).

    Raises
    ------
    InputError
        A bad port or speed, or a server that could not start (e.g. the port is taken).
    """

    def __init__(self, *, port: int = DEFAULT_PORT, speed: float | None = 1.0, host: str = "127.0.0.1",
                 name: str = "cosim", clock: Callable[[], float] = time.monotonic,
                 sleep: Callable[[float], None] = time.sleep) -> None:
        if not (isinstance(port, int) and 0 <= port <= 65535):
            raise InputError("--port", "", f"must be a TCP port 0..65535, got {port!r}")
        if speed is not None and not (speed > 0.0 and speed < float("inf")):
            raise InputError("--speed", "", f"must be a positive number or 'max', got {speed!r}")
        self.speed = speed
        self.context = foxglove.Context()
        self._clock = clock
        self._sleep = sleep
        self._lock = threading.Lock()
        self._latest: dict[str, tuple[_Channel, Any, int]] = {}
        self._wall0: float | None = None
        self._t0_s = 0.0
        self._last_ns: int | None = None
        try:
            self._server = foxglove.start_server(name=name, host=host, port=port,
                                                 capabilities=[Capability.Time],
                                                 server_listener=self, context=self.context)
        except Exception as exc:  # the SDK raises plain exceptions for socket errors
            # A port in use or not ours to bind is a bad --port, as an unwritable --out is a bad --out.
            raise InputError("--port", "", f"live view cannot serve on {host}:{port}: {exc}") from exc
        self.host = host
        self.port = int(self._server.port)
        self._stopped = False

    @property
    def url(self) -> str:
        """The address to open in Foxglove (*Open connection → Foxglove WebSocket*)."""
        return f"ws://{self.host}:{self.port}"

    # --- what the recorder calls ---------------------------------------------------------

    def tee(self, topic: str, file_channel: _Channel, live_channel: _Channel) -> TeeChannel:
        """One channel that logs to the file's channel and to this server's."""
        return TeeChannel(topic, file_channel, live_channel, self)

    def remember(self, topic: str, channel: _Channel, msg: Any, log_time: int) -> None:  # noqa: ANN401
        """Keep the latest message of a latched topic for clients that subscribe later."""
        if topic in LATCHED_TOPICS:
            with self._lock:
                self._latest[topic] = (channel, msg, log_time)

    def pace(self, t_s: float, log_time_ns: int) -> None:
        """Hold the run to ``speed`` x real time at simulated ``t_s``; broadcast the time.

        Parameters
        ----------
        t_s : float
            Simulated time, seconds.
        log_time_ns : int
            The same time as MCAP log time, nanoseconds since the Unix epoch.
        """
        if self._stopped:
            return
        if self.speed is not None:
            now = self._clock()
            if self._wall0 is None:
                self._wall0, self._t0_s = now, t_s
            ahead_s = self._wall0 + (t_s - self._t0_s) / self.speed - now
            if ahead_s > 0.0:
                self._sleep(ahead_s)
        if self._last_ns is None or log_time_ns > self._last_ns:
            self._last_ns = log_time_ns
            self._server.broadcast_time(log_time_ns)

    def stop(self) -> None:
        """Stop serving. Idempotent."""
        if not self._stopped:
            self._stopped = True
            self._server.stop()

    # --- foxglove.websocket.ServerListener -----------------------------------------------

    def on_subscribe(self, client: Client, channel: ChannelView) -> None:
        with self._lock:
            latest = self._latest.get(channel.topic)
        if latest is not None:
            live_channel, msg, log_time = latest
            # Every client of this server gets it again: harmless, each message is whole.
            live_channel.log(msg, log_time=log_time)


class TeeChannel:
    """A channel logging each message to a log file and to a live view.

    Parameters
    ----------
    topic : str
        The topic both channels carry.
    file_channel, live_channel
        The SDK channels of the recorder's and of the live view's context.
    live : LiveView
        Where latched topics keep their latest message.
    """

    __slots__ = ("topic", "_file", "_live_channel", "_live")

    def __init__(self, topic: str, file_channel: _Channel, live_channel: _Channel, live: LiveView) -> None:
        self.topic = topic
        self._file = file_channel
        self._live_channel = live_channel
        self._live = live

    def log(self, msg: Any, *, log_time: int | None = None) -> None:  # noqa: ANN401 - SDK messages
        self._file.log(msg, log_time=log_time)
        self._live_channel.log(msg, log_time=log_time)
        if log_time is not None:
            self._live.remember(self.topic, self._live_channel, msg, log_time)


def parse_speed(text: str) -> float | None:
    """``--speed K|max``: a positive factor of real time, or ``None`` for ``max``."""
    if text.strip().lower() == "max":
        return None
    try:
        value = float(text)
    except ValueError:
        raise InputError("--speed", "", f"must be a positive number or 'max', got {text!r}") from None
    if not (value > 0.0 and value < float("inf")):
        raise InputError("--speed", "", f"must be a positive number or 'max', got {text!r}")
    return value


__all__ = ["DEFAULT_PORT", "LATCHED_TOPICS", "LiveView", "SUBPROTOCOL", "TeeChannel", "parse_speed"]
