"""`strip-bag serve BAG`: a recording served to Foxglove with its playback controls.

The same server as on the live line (strip_bag.foxglove_server), with the SDK's
PlaybackControl and Time capabilities: Foxglove shows the recording's time range and its
play, pause, seek and speed controls act on this player.  Every message goes out with its
original log time (the receive time the recorder wrote) and its recorded CDR bytes under
the recorded schema, in log-time order.  No ROS needed.
"""

from __future__ import annotations

import bisect
import math
import sys
import threading
import time

from foxglove.websocket import ServerListener

from strip_bag import foxglove_server as fs
from strip_bag.bagreader import Bag, BagError, describe_damage, iter_bag

MIN_SPEED, MAX_SPEED = 0.01, 100.0
TIME_PERIOD_NS = 1_000_000_000 // 30
"""Time broadcasts to the clients at most 30 times a second of wall time."""


def clamp_speed(speed: float) -> float:
    if not isinstance(speed, (int, float)) or math.isnan(speed) or speed <= 0:
        return MIN_SPEED
    return min(max(float(speed), MIN_SPEED), MAX_SPEED)


class Player:
    """Playback state over messages sorted by log time; thread-safe (the SDK's requests
    arrive on its threads, messages go out from the player thread).

    `now_ns` maps wall time to recording time: anchor_log + (monotonic - anchor_wall) *
    speed while playing, the position while paused."""

    def __init__(self, messages, speed: float = 1.0, clock=time.monotonic_ns):
        if not messages:
            raise BagError('no message to serve')
        self.messages = messages
        self.times = [m.log_time for m in messages]
        self.start_ns, self.end_ns = self.times[0], self.times[-1]
        self.clock = clock
        self.lock = threading.Lock()
        self.speed = clamp_speed(speed)
        self.status = 'paused'
        self.index = 0  # next message to send
        self._anchor_log = self.start_ns
        self._anchor_wall = clock()

    def now_ns(self) -> int:
        if self.status != 'playing':
            return self._anchor_log
        return self._anchor_log + int((self.clock() - self._anchor_wall) * self.speed)

    def _reanchor(self):
        self._anchor_log, self._anchor_wall = min(self.now_ns(), self.end_ns), self.clock()

    def play(self):
        with self.lock:
            if self.status == 'paused':
                self._anchor_wall = self.clock()
                self.status = 'playing'

    def pause(self):
        with self.lock:
            if self.status == 'playing':
                self._reanchor()
                self.status = 'paused'

    def set_speed(self, speed: float):
        with self.lock:
            self._reanchor()
            self.speed = clamp_speed(speed)

    def seek(self, t_ns: int):
        """To t_ns (clamped to the recording); an ended playback can be played again."""
        with self.lock:
            t_ns = max(self.start_ns, min(int(t_ns), self.end_ns))
            self.index = bisect.bisect_left(self.times, t_ns)
            self._anchor_log, self._anchor_wall = t_ns, self.clock()
            if self.status == 'ended':
                self.status = 'paused'

    def due(self, limit: int = 2000):
        """(messages due now, recording time now, seconds until the next one)."""
        with self.lock:
            if self.status != 'playing':
                return [], self.now_ns(), None
            now = self.now_ns()
            stop = bisect.bisect_right(self.times, now, self.index,
                                     min(self.index + limit, len(self.times)))
            batch = self.messages[self.index:stop]
            self.index = stop
            if self.index >= len(self.messages):
                self.status = 'ended'
                self._anchor_log = self.end_ns
                return batch, self.end_ns, None
            wait = (self.times[self.index] - now) / self.speed * 1e-9
            return batch, now, max(0.0, wait)


class _Listener(ServerListener):
    def __init__(self, served: ServedBag):
        self.served = served

    def on_subscribe(self, client, channel):
        self.served.on_first_subscriber()

    def on_playback_control_request(self, request):
        return self.served.control(request)


class ServedBag:
    """The bag's channels, the player and its thread, the server."""

    def __init__(self, bag: Bag, options: fs.ServerOptions, topics=None, speed=1.0,
                 play_on_subscribe=False, loop=False):
        import foxglove
        from foxglove.websocket import Capability
        reports, contents = [], []
        messages = list(iter_bag(bag, set(topics) if topics else None, reports, contents))
        damage = describe_damage(reports)
        if damage:
            print(f'strip-bag: warning: {damage}', file=sys.stderr)
        if not messages:
            raise BagError(f'{bag.path}: no message to serve'
                           + (f' on {", ".join(topics)}' if topics else ''))
        messages.sort(key=lambda m: m.log_time)
        self.player = Player(messages, speed)
        self.loop = loop
        self.options = options
        self._play_on_subscribe = play_on_subscribe
        self._foxglove = foxglove
        self.channels = {}
        for c in contents:
            for channel in c.channels.values():
                if channel.topic in self.channels or (topics and channel.topic not in topics):
                    continue
                schema = c.schemas.get(channel.schema_id)
                fox_schema = None if schema is None else foxglove.Schema(
                    name=schema.name, encoding=schema.encoding, data=bytes(schema.data))
                self.channels[channel.topic] = foxglove.Channel(
                    channel.topic, message_encoding=channel.message_encoding,
                    schema=fox_schema)
        self.server = fs.start(options, listener=_Listener(self),
                               capabilities=[Capability.PlaybackControl, Capability.Time],
                               playback_time_range=(self.player.start_ns, self.player.end_ns))
        self.stop_event = threading.Event()
        self.sent = 0

    @property
    def url(self) -> str:
        scheme = 'wss' if self.options.tls_cert else 'ws'
        return f'{scheme}://{self.options.host}:{self.server.port}'

    def on_first_subscriber(self):
        if self._play_on_subscribe:
            self._play_on_subscribe = False
            # let the client's other subscriptions of the same request land first
            threading.Timer(0.5, self.player.play).start()

    def _state(self, did_seek=False, request_id=None):
        from foxglove.websocket import PlaybackState, PlaybackStatus
        status = {'playing': PlaybackStatus.Playing, 'paused': PlaybackStatus.Paused,
                  'ended': PlaybackStatus.Ended}[self.player.status]
        return PlaybackState(status=status, current_time=self.player.now_ns(),
                             playback_speed=self.player.speed, did_seek=did_seek,
                             request_id=request_id)

    def control(self, request):
        """A PlaybackControlRequest (play/pause, speed, optional seek) -> PlaybackState."""
        from foxglove.websocket import PlaybackCommand
        did_seek = request.seek_time is not None
        if did_seek:
            self.player.seek(request.seek_time)
        self.player.set_speed(request.playback_speed)
        if request.playback_command == PlaybackCommand.Play:
            self.player.play()
        elif request.playback_command == PlaybackCommand.Pause:
            self.player.pause()
        return self._state(did_seek, request.request_id)

    def run(self):
        """Sends what is due until stopped; announces the end of the recording."""
        last_time_wall = 0
        while not self.stop_event.is_set():
            batch, now, wait = self.player.due()
            for m in batch:
                channel = self.channels.get(m.topic)
                if channel is not None:
                    channel.log(m.data, log_time=m.log_time)
                    self.sent += 1
            wall = time.monotonic_ns()
            if batch and wall - last_time_wall >= TIME_PERIOD_NS:
                self.server.broadcast_time(now)
                last_time_wall = wall
            if self.player.status == 'ended' and batch:
                self.server.broadcast_time(now)
                self.server.broadcast_playback_state(self._state())
                fs.say(f'end of the recording ({self.sent} messages sent)')
                if self.loop:
                    self.player.seek(self.player.start_ns)
                    self.player.play()
            if wait is None or batch:
                self.stop_event.wait(0.01 if wait is None else 0.0)
            else:
                self.stop_event.wait(min(wait, 0.05))

    def close(self):
        self.stop_event.set()
        self.server.stop()


def serve(bag: Bag, options: fs.ServerOptions, topics=None, speed=1.0, play=False,
          loop=False) -> int:
    """Serves until SIGINT/SIGTERM; returns the exit code."""
    import signal
    for warning in fs.check_options(options):
        fs.say(warning, err=True)
    served = ServedBag(bag, options, topics, speed, play_on_subscribe=play, loop=loop)
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: served.stop_event.set())
    p = served.player
    fs.say(f'serving {bag.path} on {served.url} ({fs.SUBPROTOCOL}): '
           f'{len(p.messages)} messages, {len(served.channels)} topics, '
           f'{(p.end_ns - p.start_ns) * 1e-9:.1f} s; '
           + ('playing when a client subscribes' if play else 'paused: press play in Foxglove'))
    try:
        served.run()
    except KeyboardInterrupt:
        pass
    finally:
        served.close()
    return 0
