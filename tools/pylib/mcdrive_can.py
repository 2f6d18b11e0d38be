# SPDX-License-Identifier: MIT
"""Host side of the drive's CAN protocol, driven by firmware/can/mc_drive.dbc.

- parse_dbc(): a small parser for the subset of DBC the drive uses
  (BO_, SG_ little-endian, VAL_, SIG_VALTYPE_).
- Protocol: encode/decode by message name for any node id
  (identifier = (msg << 4) | node; the DBC lists node 1).
- UdpLoopBus: python-can bus for the CI loopback transport "udp:PORT"
  (same wire format and slot rules as host_sim/can/mc_tp.c).
- open_bus(): "udp:PORT" -> UdpLoopBus, anything else -> python-can socketcan.
"""
import os
import re
import select
import socket
import struct
import time

try:
    import can  # Debian python3-can; only the DBC parser works without it
except ImportError:  # pragma: no cover
    can = None

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_DBC = os.path.join(HERE, "..", "..", "firmware", "can", "mc_drive.dbc")

NODE_BITS = 4
UDP_SLOTS = 8
FRAME = struct.Struct("<IB3x8s")


class Signal:
    def __init__(self, name, start, length, signed, scale, offset, unit):
        self.name, self.start, self.length = name, start, length
        self.signed, self.scale, self.offset, self.unit = signed, scale, offset, unit
        self.is_float = False
        self.values = {}

    def decode(self, data):
        raw = int.from_bytes(bytes(data).ljust(8, b"\0"), "little")
        v = (raw >> self.start) & ((1 << self.length) - 1)
        if self.is_float:
            return struct.unpack("<f", struct.pack("<I", v))[0]
        if self.signed and v & (1 << (self.length - 1)):
            v -= 1 << self.length
        return v * self.scale + self.offset

    def encode_raw(self, value):
        if self.is_float:
            return struct.unpack("<I", struct.pack("<f", value))[0]
        v = int(round((value - self.offset) / self.scale))
        lo = -(1 << (self.length - 1)) if self.signed else 0
        hi = (1 << (self.length - 1)) - 1 if self.signed else (1 << self.length) - 1
        if not lo <= v <= hi:
            raise ValueError("%s: %r does not fit %d bits" % (self.name, value, self.length))
        return v & ((1 << self.length) - 1)


class Message:
    def __init__(self, can_id, name, dlc, sender):
        self.id, self.name, self.dlc, self.sender = can_id, name, dlc, sender
        self.code = can_id >> NODE_BITS
        self.signals = []

    def signal(self, name):
        for s in self.signals:
            if s.name == name:
                return s
        raise KeyError(name)


_BO = re.compile(r"^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+(\w+)")
_SG = re.compile(r"^\s+SG_\s+(\w+)\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*\(([^,]+),([^)]+)\)"
                 r"\s*\[[^]]*\]\s*\"([^\"]*)\"")
_VAL = re.compile(r"^VAL_\s+(\d+)\s+(\w+)\s+(.*);")
_VT = re.compile(r"^SIG_VALTYPE_\s+(\d+)\s+(\w+)\s*:\s*(\d)\s*;")


def parse_dbc(path=DEFAULT_DBC):
    msgs = {}
    cur = None
    with open(path, encoding="ascii") as f:
        for line in f:
            m = _BO.match(line)
            if m:
                cur = Message(int(m[1]), m[2], int(m[3]), m[4])
                msgs[cur.id] = cur
                continue
            m = _SG.match(line)
            if m and cur is not None:
                if m[4] != "1":
                    raise ValueError("only Intel (little-endian) signals are used: " + line)
                cur.signals.append(Signal(m[1], int(m[2]), int(m[3]), m[5] == "-",
                                          float(m[6]), float(m[7]), m[8]))
                continue
            if not line.strip():
                cur = None
            m = _VT.match(line)
            if m:
                msgs[int(m[1])].signal(m[2]).is_float = m[3] == "1"
                continue
            m = _VAL.match(line)
            if m:
                pairs = re.findall(r"(-?\d+)\s+\"([^\"]*)\"", m[3])
                msgs[int(m[1])].signal(m[2]).values = {int(k): v for k, v in pairs}
    return msgs


# The parameter table of docs/can.md, generated from the configuration
# schema (firmware/core/mc_config_schema.h) and checked against it by the
# config.schema test: the ranges the drive applies to a PARAM_SET.
CAN_MD = os.path.join(HERE, "..", "..", "docs", "can.md")
_PROW = re.compile(r"^\|\s*\d+\s*\|\s*`(\w+)`\s*\|[^|]*\|\s*([-+0-9.eE]+)\s*\u2026\s*"
                   r"([-+0-9.eE]+)(,\s*whole)?\s*\|\s*(yes|no)\s*\|")


def param_ranges(path=CAN_MD):
    """{name: {min, max, live, integer}} from the drive's own table (the
    schema's rows, as docs/can.md prints them between the param-table
    markers), so the tool names the limits the drive applies; {} if the
    file is not there."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError:
        return {}
    out = {}
    inside = False
    for line in text.splitlines():
        if "param-table begin" in line:
            inside = True
            continue
        if "param-table end" in line:
            break
        m = _PROW.match(line) if inside else None
        if m:
            out[m[1]] = {"name": m[1], "min": float(m[2]), "max": float(m[3]),
                         "live": m[5] == "yes", "integer": m[4] is not None}
    return out


class Protocol:
    """Encode/decode by message name for one node."""

    def __init__(self, node=1, dbc=DEFAULT_DBC):
        if not 1 <= node <= 15:
            raise ValueError("node id must be 1..15")
        self.node = node
        self.by_name = {m.name: m for m in parse_dbc(dbc).values()}
        self.by_code = {m.code: m for m in self.by_name.values()}
        self.errors = self.by_name["error"].signal("code").values
        self.states = self.by_name["heartbeat"].signal("state").values
        self.param_src = self.by_name["heartbeat"].signal("param_src").values
        self.params = {v: k for k, v in self.by_name["param_set"].signal("param").values.items()}
        self._plans = {}

    def can_id(self, name):
        return (self.by_name[name].code << NODE_BITS) | self.node

    def encode(self, name, **values):
        m = self.by_name[name]
        raw = 0
        for s in m.signals:
            raw |= s.encode_raw(values.pop(s.name)) << s.start
        if values:
            raise KeyError("unknown signals for %s: %s" % (name, ", ".join(values)))
        data = raw.to_bytes(8, "little")[:m.dlc]
        return can.Message(arbitration_id=self.can_id(name), data=data, is_extended_id=False)

    def decode(self, msg):
        """(name, {signal: value}) for a frame of this node, else None."""
        if msg.is_extended_id:
            return None
        return self.decode_raw(msg.arbitration_id, msg.data)

    def decode_raw(self, can_id, data):
        """decode() of an 11-bit id and its data bytes: one integer per
        frame and a precomputed (name, shift, mask, sign bit, scale, offset)
        per signal (a loaded host decodes 3,000 telemetry frames/s)."""
        if (can_id & 0xF) != self.node:
            return None
        m = self.by_code.get(can_id >> NODE_BITS)
        if m is None or len(data) != m.dlc:
            return None
        plan = self._plans.get(m.code)
        if plan is None:
            plan = self._plans[m.code] = [
                (s.name, s.start, (1 << s.length) - 1,
                 (1 << (s.length - 1)) if s.signed else 0, s.scale, s.offset, s.is_float)
                for s in m.signals]
        raw = int.from_bytes(data, "little")
        out = {}
        for name, start, mask, sign, scale, offset, is_float in plan:
            v = (raw >> start) & mask
            if is_float:
                out[name] = struct.unpack("<f", struct.pack("<I", v))[0]
                continue
            if sign and v & sign:
                v -= sign << 1
            out[name] = v * scale + offset
        return m.name, out

    def param_id(self, name_or_id):
        if str(name_or_id).isdigit():
            pid = int(name_or_id)
            if pid in self.params.values():
                return pid
        elif name_or_id in self.params:
            return self.params[name_or_id]
        raise KeyError("unknown parameter '%s' (known: %s)" % (name_or_id, ", ".join(self.params)))

    def param_name(self, pid):
        for k, v in self.params.items():
            if v == pid:
                return k
        return str(pid)


class _NoCan:
    BusABC = object


# Ancillary data every host socket asks for (both buses): the kernel's
# receive timestamp of the frame (SO_TIMESTAMPNS) and the socket's
# cumulative count of frames dropped because its receive queue was full
# (SO_RXQ_OVFL; Linux >= 2.6.33, SocketCAN and UDP alike).
SO_RXQ_OVFL = getattr(socket, "SO_RXQ_OVFL", 40)
SO_TIMESTAMPNS = getattr(socket, "SO_TIMESTAMPNS", 35)
_CMSG_SPACE = socket.CMSG_SPACE(4) + socket.CMSG_SPACE(16)
_TS = struct.Struct("=qq")
_U32 = struct.Struct("=I")
# Receive queue of a host tool: the drive's full telemetry (3 frames per
# tick at 1 kHz) for RX_QUEUE_S of the drive's time. A queue that holds more
# only adds latency once the host falls behind (a reply then waits behind
# seconds of telemetry); frames beyond it are dropped by the kernel and
# counted (SO_RXQ_OVFL), so a tool can say how many it lost.
RX_QUEUE_S = 1.0
RX_FRAMES_PER_S = 3000
RX_SKB_BYTES = 1024   # kernel accounting per queued frame (skb truesize, about 0.6-1 KiB)


def _rx_options(sock):
    """Timestamps, the drop counter and a receive queue sized for the
    telemetry rate (SO_RCVBUFFORCE where allowed, else SO_RCVBUF up to
    net.core.rmem_max); returns the queue size the kernel granted."""
    sock.setsockopt(socket.SOL_SOCKET, SO_TIMESTAMPNS, 1)
    sock.setsockopt(socket.SOL_SOCKET, SO_RXQ_OVFL, 1)
    # The kernel doubles the value for its bookkeeping.
    want = int(RX_QUEUE_S * RX_FRAMES_PER_S * RX_SKB_BYTES) // 2
    for opt in (getattr(socket, "SO_RCVBUFFORCE", None), socket.SO_RCVBUF):
        if opt is None:
            continue
        try:
            sock.setsockopt(socket.SOL_SOCKET, opt, want)
            break
        except OSError:
            continue
    return sock.getsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF)


class _RxStats:
    """The two buses' common part. recvmsg with the ancillary data of _rx_options: (payload, kernel
    timestamp); keeps `dropped`, the kernel's count of frames this socket
    lost to a full queue since it was opened."""

    dropped = 0
    rx_time = 0.0

    def _recvmsg(self, size):
        data, anc, _, _ = self.sock.recvmsg(size, _CMSG_SPACE)
        ts = None
        for level, typ, c in anc:
            if level != socket.SOL_SOCKET:
                continue
            if typ == SO_RXQ_OVFL and len(c) >= 4:
                self.dropped = _U32.unpack_from(c)[0]
            elif typ == SO_TIMESTAMPNS and len(c) >= 16:
                sec, ns = _TS.unpack_from(c)
                ts = sec + ns * 1e-9
        self.rx_time = ts if ts is not None else time.time()
        return data, self.rx_time

    # python-can's side, one for both buses (each has recv_raw and sock);
    # first in the bases so these override BusABC's.
    def _recv_internal(self, timeout):
        r = self.recv_raw(timeout)
        if r is None:
            return None, True
        return can.Message(arbitration_id=r[0], data=r[1], is_extended_id=False,
                           timestamp=r[2], channel=self.channel_info), True

    def shutdown(self):
        self.sock.close()
        super().shutdown()


class UdpLoopBus(_RxStats, (can or _NoCan).BusABC):
    """python-can bus on the loopback "udp:PORT" bus of host_sim/can/mc_tp.c."""

    def __init__(self, channel, **kwargs):
        if not channel.startswith("udp:"):
            raise ValueError("UdpLoopBus channel is udp:PORT")
        self.base = int(channel[4:])
        if not 1024 <= self.base <= 65535 - UDP_SLOTS:
            raise ValueError("udp bus port out of range")
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.rcvbuf = _rx_options(self.sock)
        self.own = None
        for i in range(UDP_SLOTS):
            try:
                self.sock.bind(("127.0.0.1", self.base + i))
                self.own = self.base + i
                break
            except OSError:
                continue
        if self.own is None:
            self.sock.close()
            raise OSError("no free slot on udp bus %s" % channel)
        self.sock.setblocking(False)
        self.channel_info = "udp loopback bus %s (slot port %d)" % (channel, self.own)
        self._accept = None
        super().__init__(channel=channel, **kwargs)

    def _apply_filters(self, filters):
        # The loopback bus has no kernel filters: the same rule in python,
        # before a Message is built (an emulated or loaded host reads fewer
        # frames per second than the HIL loop sends).
        self._accept = None if not filters else [
            (f["can_id"] & f["can_mask"], f["can_mask"]) for f in filters
            if not f.get("extended", False)]

    def send(self, msg, timeout=None):
        w = FRAME.pack(msg.arbitration_id, len(msg.data), bytes(msg.data).ljust(8, b"\0"))
        for i in range(UDP_SLOTS):
            port = self.base + i
            if port != self.own:
                try:
                    self.sock.sendto(w, ("127.0.0.1", port))
                except OSError:
                    pass  # an empty slot: like a bus with fewer nodes

    def recv_raw(self, timeout):
        """(can_id, data, kernel receive time) of the next frame that passes
        the filters, or None after timeout s."""
        end = None if timeout is None else time.monotonic() + timeout
        while True:
            try:
                w, ts = self._recvmsg(64)
            except (BlockingIOError, ConnectionRefusedError):
                left = None if end is None else end - time.monotonic()
                if left is not None and left <= 0:
                    return None
                select.select([self.sock], [], [], left)
                continue
            if len(w) < FRAME.size:
                continue
            cid, dlc, data = FRAME.unpack_from(w)
            if cid > 0x7FF or dlc > 8:
                continue
            acc = self._accept
            if acc is not None and not any((cid & m) == i for i, m in acc):
                continue
            return cid, data[:dlc], ts


    def drain(self):
        """Discard every datagram queued on the socket (no Message objects)."""
        while True:
            try:
                self._recvmsg(64)
            except (BlockingIOError, ConnectionRefusedError):
                return



_CAN_FRAME = struct.Struct("=IB3x8s")
_CAN_FILTER = struct.Struct("=II")
_CAN_EFF_FLAG, _CAN_RTR_FLAG, _CAN_ERR_FLAG = 0x80000000, 0x40000000, 0x20000000


class RawCanBus(_RxStats, (can or _NoCan).BusABC):
    """SocketCAN (can0, vcan0) on a CAN_RAW socket of our own, not
    python-can's: kernel filters, the receive queue sized for the telemetry
    rate, the kernel's drop counter and receive timestamps (python-can's
    socketcan reader accepts the timestamp alone), and a receive path without
    a Message per frame (recv_raw), which an emulated or loaded machine needs
    to keep up with 3,000 telemetry frames/s."""

    def __init__(self, channel, can_filters=None, **kwargs):
        self.sock = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
        try:
            self.rcvbuf = _rx_options(self.sock)
            self.sock.bind((channel,))
        except OSError:
            self.sock.close()
            raise
        self.sock.setblocking(False)
        self.channel_info = "socketcan %s" % channel
        super().__init__(channel=channel, can_filters=can_filters, **kwargs)

    def _apply_filters(self, filters):
        flt = [] if filters is None else [f for f in filters if not f.get("extended", False)]
        if filters is None:
            raw = _CAN_FILTER.pack(0, 0)
        else:
            raw = b"".join(_CAN_FILTER.pack(f["can_id"], f["can_mask"] | _CAN_EFF_FLAG |
                                            _CAN_RTR_FLAG) for f in flt)
        self.sock.setsockopt(socket.SOL_CAN_RAW, socket.CAN_RAW_FILTER, raw)

    def send(self, msg, timeout=None):
        data = bytes(msg.data)
        cid = msg.arbitration_id | (_CAN_EFF_FLAG if msg.is_extended_id else 0)
        end = time.monotonic() + (timeout or 0.0)
        while True:
            try:
                self.sock.send(_CAN_FRAME.pack(cid, len(data), data.ljust(8, b"\0")))
                return
            except (BlockingIOError, OSError) as e:
                # ENOBUFS: the interface's TX queue is full (a real bus that
                # is off or saturated)
                left = end - time.monotonic()
                if left <= 0:
                    raise can.CanOperationError("send failed: %s" % e)
                select.select([], [self.sock], [], left)

    def recv_raw(self, timeout):
        end = None if timeout is None else time.monotonic() + timeout
        while True:
            try:
                w, ts = self._recvmsg(16)
            except BlockingIOError:
                left = None if end is None else end - time.monotonic()
                if left is not None and left <= 0:
                    return None
                select.select([self.sock], [], [], left)
                continue
            if len(w) < 16:
                continue  # CAN FD frames are not ours
            cid, dlc, data = _CAN_FRAME.unpack_from(w)
            if cid & (_CAN_EFF_FLAG | _CAN_RTR_FLAG | _CAN_ERR_FLAG) or dlc > 8:
                continue
            return cid, data[:dlc], ts


    def drain(self):
        while True:
            try:
                self._recvmsg(16)
            except BlockingIOError:
                return



def host_filters(node, dbc=DEFAULT_DBC, leave_out=("hil_dac",)):
    """Receive filters for a host tool: what the drive of this node sends,
    except the HIL DAC frames (1 kHz of traffic no host tool reads). On
    SocketCAN the kernel applies them, so the plant's traffic never reaches
    python (an emulated machine cannot read 5,000 frames/s)."""
    out = []
    for m in parse_dbc(dbc).values():
        if m.sender == "DRIVE" and m.name not in leave_out:
            out.append({"can_id": (m.code << NODE_BITS) | node, "can_mask": 0x7FF,
                        "extended": False})
    return out


def open_bus(iface, node):
    """Bus for iface with receive filters for this node's drive."""
    filters = host_filters(node)
    if iface.startswith("udp:"):
        return UdpLoopBus(iface, can_filters=filters)
    if not hasattr(socket, "AF_CAN"):
        raise OSError("this Python has no AF_CAN (SocketCAN)")
    return RawCanBus(iface, can_filters=filters)
