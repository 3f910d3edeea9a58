"""A MAVLink 2 link over TCP or UDP (pymavlink's common dialect for encoding and parsing; the sockets are our own,
so nothing global of pymavlink.mavutil is touched in the host's interpreter), used by the MavlinkBridge FMU and
by the peer autopilot ``orchestrator.hil.peer``.

Connection strings (as pymavlink's mavutil spells them):

* ``tcp:HOST:PORT``: connect to a listening peer (retried until ``connect_timeout``);
* ``tcpin:HOST:PORT``: listen and accept one peer (PX4's simulator_mavlink connects to the simulator on TCP 4560);
* ``udpout:HOST:PORT``: send datagrams to HOST:PORT and take replies from there only;
* ``udpin:HOST:PORT``: bind HOST:PORT; the peer is whoever sends the first datagram (its HEARTBEAT), and the
  socket is then connected to it: datagrams from anyone else on that port (an injected HIL_ACTUATOR_CONTROLS)
  are dropped. No SO_REUSEADDR on UDP, so a second run cannot bind the same port and split the traffic;
* ``serial:DEVICE:BAUD``: a serial device (a flight controller's USB or telemetry port, or one end of a pty
  pair), raw 8N1 at BAUD.

Which side a message names as missing is ``peer_name`` ("the autopilot" for the bridge, "the bridge" for the
peer autopilot), so a user reading it knows which program to look at.

:meth:`MavlinkLink.bind` listens or binds ahead of :meth:`MavlinkLink.open` (which does it otherwise), for a caller
that must be reachable before it starts waiting.

Every wait has a wall-clock deadline; a peer that closes the connection, refuses it or stays silent past the
deadline raises :class:`LinkError` with a message saying which and where.
"""
from __future__ import annotations

import select
import socket
import time

KINDS = ("tcp", "tcpin", "udpout", "udpin", "serial")
BAUD_RATES = (9600, 19200, 38400, 57600, 115200, 230400, 460800, 500000, 921600, 1000000, 1500000, 2000000,
              3000000)
_RETRY_S = 0.05
WAIT_MAX_S = 1e6  # the longest wait a deadline may be (11.6 days): select() overflows far beyond it


class LinkError(RuntimeError):
    """The peer is gone, refused, or did not answer in time (the message says which, and the connection)."""


def load_dialect():
    """pymavlink's MAVLink 2 common dialect, or a LinkError saying how to install it."""
    try:
        from pymavlink.dialects.v20 import common
    except ImportError as exc:
        import sys
        raise LinkError(f"needs pymavlink, which the Python running this FMU ({sys.executable}) cannot import "
                        f"({exc}); install it there: pip install 'quadrotor-cosim[hil]' (or pip install pymavlink)"
                        ) from None
    return common


def parse_connection(text: str) -> tuple[str, str, int]:
    """(kind, host, port) of ``tcp:HOST:PORT`` etc.; ValueError naming what is wrong."""
    parts = text.strip().split(":")
    expected = "KIND:HOST:PORT with KIND one of " + ", ".join(KINDS) + " (e.g. tcpin:127.0.0.1:4560)"
    if len(parts) != 3 or parts[0] not in KINDS or not parts[1]:
        raise ValueError(f"connection {text!r} is not {expected}")
    if parts[0] == "serial":
        try:
            baud = int(parts[2])
        except ValueError:
            raise ValueError(f"connection {text!r}: baud rate {parts[2]!r} is not a number") from None
        if baud not in BAUD_RATES:
            raise ValueError(f"connection {text!r}: baud rate {baud} is not one of "
                             + ", ".join(map(str, BAUD_RATES)))
        return parts[0], parts[1], baud
    try:
        port = int(parts[2])
    except ValueError:
        raise ValueError(f"connection {text!r}: port {parts[2]!r} is not a number") from None
    if not 0 < port < 65536:
        raise ValueError(f"connection {text!r}: port {port} is not in 1..65535")
    return parts[0], parts[1], port


class _Writer:
    """The file pymavlink's MAVLink.send writes to: our socket."""

    def __init__(self, link: "MavlinkLink"):
        self.link = link

    def write(self, buf: bytes) -> None:
        self.link.write(buf)


class MavlinkLink:
    """One MAVLink connection: ``mav`` encodes and sends (``link.mav.hil_sensor_send(...)``), :meth:`receive`
    returns the messages that arrive before a deadline."""

    def __init__(self, connection: str, system_id: int, component_id: int, peer_name: str = "the autopilot"):
        self.connection = connection
        self.peer_name = peer_name
        self.kind, self.host, self.port = parse_connection(connection)
        dialect = load_dialect()
        self.dialect = dialect
        self.mav = dialect.MAVLink(_Writer(self), srcSystem=system_id, srcComponent=component_id)
        self.mav.robust_parsing = True  # a corrupted message is skipped, not an exception
        self.sock: socket.socket | None = None
        self._listener: socket.socket | None = None
        self._peer = None  # udpin: the address the first datagram came from
        self._pending: list = []  # messages of that datagram, returned by the next receive
        self._open_timeout = 0.0

    # ------------------------------------------------------------------ opening
    def bind(self) -> None:
        """tcpin: bind and listen; udpin: bind (no-ops for the other kinds, and once done)."""
        if (self.kind == "tcpin" and self._listener is None) or (self.kind == "udpin" and self.sock is None):
            self._opening(self._bind)

    def _bind(self) -> None:
        if self.kind == "tcpin":
            listener = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
            self._listener = listener
            # TCP only: lets a new run listen while the last one's connection is in TIME_WAIT; two listeners on one
            # port are still refused. (On UDP it would let two sockets share the port and split the datagrams.)
            listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            listener.bind((self.host, self.port))
            listener.listen(1)
        else:
            self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            self.sock.bind((self.host, self.port))

    def open(self, timeout: float) -> None:
        """Connect, listen and accept, or bind, within ``timeout`` seconds of wall time."""
        self._open_timeout = timeout
        self.bind()
        self._opening(self._open, time.monotonic() + timeout)

    def _opening(self, action, *args) -> None:
        """``action(*args)``; an OSError becomes a LinkError naming the connection, and any failure closes."""
        try:
            action(*args)
        except OSError as exc:
            self.close()
            raise LinkError(f"{self.kind}:{self.host}:{self.port}: {exc.strerror or exc}") from None
        except LinkError:
            self.close()
            raise

    def _open(self, deadline: float) -> None:
        if self.kind == "tcp":
            self.sock = self._connect_tcp(deadline)
        elif self.kind == "tcpin":
            self.sock = self._accept_tcp(deadline)
        elif self.kind == "udpout":
            self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            self.sock.connect((self.host, self.port))
        elif self.kind == "serial":
            self.sock = _SerialPort(self.host, self.port)
        else:
            self._wait_for_udp_peer(deadline)
        if self.kind.startswith("tcp"):
            self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)  # one small message per step

    def _connect_tcp(self, deadline: float) -> socket.socket:
        while True:
            try:
                return socket.create_connection((self.host, self.port), timeout=max(deadline - time.monotonic(), 0.01))
            except (ConnectionRefusedError, socket.timeout) as exc:
                if time.monotonic() + _RETRY_S >= deadline:  # the peer may start after us: retry until the deadline
                    raise LinkError(f"tcp:{self.host}:{self.port}: {self.peer_name} did not accept the connection within the "
                                    f"connect timeout ({self._open_timeout:g} s; {exc.strerror or exc})") from None
                time.sleep(_RETRY_S)

    def _accept_tcp(self, deadline: float) -> socket.socket:
        listener = self._listener
        ready, _, _ = select.select([listener], [], [], max(deadline - time.monotonic(), 0.0))
        if not ready:
            raise LinkError(f"tcpin:{self.host}:{self.port}: {self.peer_name} did not connect within the connect timeout "
                            f"({self._open_timeout:g} s)")
        sock, _ = listener.accept()
        listener.close()
        self._listener = None
        return sock

    def _wait_for_udp_peer(self, deadline: float) -> None:
        ready, _, _ = select.select([self.sock], [], [], max(deadline - time.monotonic(), 0.0))
        if not ready:
            raise LinkError(f"udpin:{self.host}:{self.port}: no datagram from {self.peer_name} within the connect "
                            f"timeout ({self._open_timeout:g} s) "
                            f"(with udpin {self.peer_name} must send first, e.g. its HEARTBEAT)")
        data, self._peer = self.sock.recvfrom(65536)
        self.sock.connect(self._peer)  # from now on the kernel takes datagrams from this peer only
        self._pending = self._parse(data)

    # ------------------------------------------------------------------ traffic
    def write(self, buf: bytes) -> None:
        try:
            if self.kind.startswith("udp") or self.kind == "serial":
                self.sock.send(buf)
            else:
                self.sock.sendall(buf)
        except OSError as exc:
            raise self._gone(exc) from None

    def _gone(self, exc: OSError) -> LinkError:
        """The error of a send or receive that failed: a TCP peer's FIN, RST or a broken pipe is the autopilot
        closing the connection (it exited or was killed); on connected UDP, ECONNREFUSED is ICMP port unreachable."""
        if isinstance(exc, (BrokenPipeError, ConnectionResetError)):
            return LinkError(f"{self.connection}: {self.peer_name} closed the connection ({exc.strerror})")
        return LinkError(f"{self.connection}: {self.peer_name} is gone ({exc.strerror or exc})")

    def receive(self, deadline: float) -> list:
        """The messages that arrive until some do or ``deadline`` (time.monotonic) passes (then [])."""
        if self._pending:
            messages, self._pending = self._pending, []
            return messages
        while True:
            remaining = deadline - time.monotonic()
            if remaining <= 0.0:
                return []
            ready, _, _ = select.select([self.sock], [], [], remaining)
            if not ready:
                return []
            try:
                data, sender = self.sock.recvfrom(65536)
            except OSError as exc:
                raise self._gone(exc) from None
            if self._peer is not None and sender != self._peer:
                continue  # udpin: queued from someone else before the socket was connected to the peer
            if not data and self.kind.startswith("tcp"):
                raise LinkError(f"{self.connection}: {self.peer_name} closed the connection")
            messages = self._parse(data)
            if messages:
                return messages

    def drain(self) -> list:
        """Every message that has arrived, without waiting."""
        messages, self._pending = self._pending, []
        while select.select([self.sock], [], [], 0.0)[0]:
            try:
                data, sender = self.sock.recvfrom(65536)
            except OSError as exc:
                raise self._gone(exc) from None
            if self._peer is not None and sender != self._peer:
                continue
            if not data:
                if self.kind.startswith("tcp"):
                    raise LinkError(f"{self.connection}: {self.peer_name} closed the connection")
                break
            messages += self._parse(data)
        return messages

    def _parse(self, data: bytes) -> list:
        return [m for m in (self.mav.parse_buffer(data) or ()) if m.get_type() != "BAD_DATA"]

    def close(self) -> None:
        for s in (self.sock, self._listener):
            if s is not None:
                s.close()
        self.sock = self._listener = None


class _SerialPort:
    """A serial device in raw 8N1 mode at a baud rate, with the socket calls MavlinkLink uses (send, recvfrom,
    fileno for select, close)."""

    def __init__(self, device: str, baud: int):
        import os
        import termios
        import tty

        self.fd = os.open(device, os.O_RDWR | os.O_NOCTTY | os.O_NONBLOCK)
        try:
            tty.setraw(self.fd)
            attributes = termios.tcgetattr(self.fd)
            speed = getattr(termios, f"B{baud}", None)
            if speed is not None:  # a pty takes any speed and ignores it
                attributes[4] = attributes[5] = speed
            attributes[2] &= ~(termios.PARENB | termios.CSTOPB | termios.CRTSCTS)  # 8N1, no flow control
            termios.tcsetattr(self.fd, termios.TCSANOW, attributes)
        except (OSError, termios.error) as exc:
            os.close(self.fd)
            raise OSError(getattr(exc, "errno", None), f"{device} is not a serial device ({exc})") from None

    def fileno(self) -> int:
        return self.fd

    def send(self, buf: bytes) -> None:
        import os

        view = memoryview(buf)
        while view:
            try:
                view = view[os.write(self.fd, view):]
            except BlockingIOError:
                select.select([], [self.fd], [], 1.0)

    def recvfrom(self, size: int):
        import os

        try:
            data = os.read(self.fd, size)
        except BlockingIOError:
            return b"", None
        except OSError as exc:
            if exc.errno == 5:  # EIO: the other end of a pty was closed
                raise BrokenPipeError(32, "the device was closed") from None
            raise
        if not data:
            raise BrokenPipeError(32, "the device was closed")
        return data, None

    def close(self) -> None:
        import os

        os.close(self.fd)
