#!/usr/bin/python3
"""Holds every packet of an iptables NFQUEUE for a fixed time, then accepts it: a network delay
without netem (this kernel has none). Talks nfnetlink_queue over a raw netlink socket (no
libnetfilter_queue); packets keep their order, so one batch verdict releases every packet that
is due. Used by tools/fault-net/run for delay_tracker_dome_20ms, one instance per namespace.

  nfq_delay.py --queue N --delay-ms MS     prints "bound queue N" once ready; SIGTERM ends it
"""
import argparse
import collections
import select
import signal
import socket
import struct
import sys
import time

NETLINK_NETFILTER = 12
NFNL_SUBSYS_QUEUE = 3
NFQNL_MSG_PACKET, NFQNL_MSG_VERDICT_BATCH, NFQNL_MSG_CONFIG = 0, 3, 2
NFQA_PACKET_HDR, NFQA_VERDICT_HDR = 1, 2
NFQA_CFG_CMD, NFQA_CFG_PARAMS, NFQA_CFG_QUEUE_MAXLEN = 1, 2, 3
NFQNL_CFG_CMD_BIND = 1
NFQNL_COPY_META = 1
NLM_F_REQUEST, NLM_F_ACK = 1, 4
NLMSG_ERROR = 2
NF_ACCEPT = 1


def attr(kind, payload):
    n = 4 + len(payload)
    return struct.pack("=HH", n, kind) + payload + b"\0" * ((4 - n % 4) % 4)


def message(msg_type, queue, attrs, flags=NLM_F_REQUEST, seq=0):
    body = struct.pack("=BBH", socket.AF_UNSPEC, 0, socket.htons(queue)) + b"".join(attrs)
    return struct.pack("=IHHII", 16 + len(body), (NFNL_SUBSYS_QUEUE << 8) | msg_type, flags, seq,
                       0) + body


def request(sock, msg_type, queue, attrs, seq):
    """Sends a config request and waits for its acknowledgement; raises on an error."""
    sock.send(message(msg_type, queue, attrs, NLM_F_REQUEST | NLM_F_ACK, seq))
    while True:
        data = sock.recv(65536)
        off = 0
        while off + 16 <= len(data):
            length, kind, _, rseq, _ = struct.unpack_from("=IHHII", data, off)
            if kind == NLMSG_ERROR and rseq == seq:
                err = struct.unpack_from("=i", data, off + 16)[0]
                if err:
                    raise OSError(-err, "nfnetlink_queue config")
                return
            off += (length + 3) & ~3


def packet_ids(data):
    """The packet ids of every NFQNL_MSG_PACKET in one receive buffer."""
    off = 0
    while off + 16 <= len(data):
        length, kind, _, _, _ = struct.unpack_from("=IHHII", data, off)
        if length < 16:
            return
        if kind == (NFNL_SUBSYS_QUEUE << 8) | NFQNL_MSG_PACKET:
            a = off + 20  # nlmsghdr 16 + nfgenmsg 4
            while a + 4 <= off + length:
                alen, akind = struct.unpack_from("=HH", data, a)
                if alen < 4:
                    break
                if akind & 0x7FFF == NFQA_PACKET_HDR:
                    yield struct.unpack_from("!I", data, a + 4)[0]
                a += (alen + 3) & ~3
        off += (length + 3) & ~3


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--queue", type=int, required=True)
    p.add_argument("--delay-ms", type=float, required=True)
    a = p.parse_args()
    if not 0 <= a.queue <= 65535 or not 0 <= a.delay_ms <= 10000:
        print("nfq_delay.py: --queue 0..65535, --delay-ms 0..10000", file=sys.stderr)
        return 2
    delay = a.delay_ms / 1000
    sock = socket.socket(socket.AF_NETLINK, socket.SOCK_RAW, NETLINK_NETFILTER)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 8 << 20)
    sock.bind((0, 0))
    request(sock, NFQNL_MSG_CONFIG, a.queue,
            [attr(NFQA_CFG_CMD, struct.pack("!BBH", NFQNL_CFG_CMD_BIND, 0, 0))], 1)
    request(sock, NFQNL_MSG_CONFIG, a.queue,
            [attr(NFQA_CFG_PARAMS, struct.pack("!IB", 0, NFQNL_COPY_META)),
             attr(NFQA_CFG_QUEUE_MAXLEN, struct.pack("!I", 16384))], 2)
    print(f"bound queue {a.queue}, delay {a.delay_ms} ms", flush=True)
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    held = collections.deque()  # (due, id), in arrival order
    received = 0
    # Cheap next to the loop on the same cores: at most one wake-up per 1 ms tick while
    # packets are held (the socket drained in one go, every due packet released by one batch
    # verdict), not one per packet (several kHz); a packet is held 20-21 ms.
    tick = 0.001
    sock.setblocking(False)
    while not stop:
        if held:
            time.sleep(max(0.0, min(held[0][0], time.monotonic() + tick) - time.monotonic()))
        else:
            try:
                select.select([sock], [], [], 0.5)
            except InterruptedError:
                continue
        now = time.monotonic()
        while True:
            try:
                data = sock.recv(1 << 20)
            except BlockingIOError:
                break
            except OSError:  # ENOBUFS: the kernel dropped messages; go on
                continue
            for pid in packet_ids(data):
                held.append((now + delay, pid))
                received += 1
        now = time.monotonic()
        last = None
        while held and held[0][0] <= now:
            last = held.popleft()[1]
        if last is not None:
            sock.setblocking(True)
            sock.send(message(NFQNL_MSG_VERDICT_BATCH, a.queue,
                              [attr(NFQA_VERDICT_HDR, struct.pack("!II", NF_ACCEPT, last))]))
            sock.setblocking(False)
    print(f"released {received - len(held)} of {received} packets", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
