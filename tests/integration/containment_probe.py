#!/usr/bin/env python3
"""What another host could send to Kestrel (tests/integration/containment.sh).

  lcm LINKS_YAML VEHICLE COUNT [--unicast ADDR] [--only LINK] [--lo]
      COUNT LCM short messages ("LC02", sequence, channel, NUL) with 16 random
      bytes of payload, on every link's group and port (or one link's): too
      short for any Kestrel message, so a node that takes one refuses and
      counts it. --unicast also sends each to ADDR:port; --lo sends on the
      loopback interface (as the nodes do), else by the routing table.
  ros ADDR PORT...
      a TCP connection to each ADDR:PORT (the nodes' XML-RPC and TCPROS
      servers); prints "answered PORT" for each that accepts, "closed PORT"
      for each that does not.
"""
import os
import random
import socket
import struct
import sys

import yaml


def links(path):
    with open(path) as f:
        for name, link in yaml.safe_load(f)['links'].items():
            url = link['url'][len('udpm://'):].split('?')[0]
            group, port = url.split(':')
            yield name, link['channel'], group, int(port)


def lcm(args):
    path, vehicle, count = args[0], args[1], int(args[2])
    unicast = args[args.index('--unicast') + 1] if '--unicast' in args else None
    only = args[args.index('--only') + 1] if '--only' in args else None
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 1)
    if '--lo' in args:
        s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_IF,
                     struct.pack('4s4si', bytes(4), bytes(4), socket.if_nametoindex('lo')))
    sent = 0
    for name, channel, group, port in links(path):
        if only and name != only:
            continue
        for seq in range(count):
            datagram = struct.pack('>II', 0x4c433032, seq) + f'{vehicle}/{channel}'.encode() + b'\0' + os.urandom(16)
            for to in [group] + ([unicast] if unicast else []):
                s.sendto(datagram, (to, port))
                sent += 1
    print(f'sent {sent} datagrams')


def ros(args):
    addr = args[0]
    for port in args[1:]:
        try:
            socket.create_connection((addr, int(port)), timeout=2.0).close()
            print('answered', port)
        except OSError:
            print('closed', port)


if __name__ == '__main__':
    random.seed(1)
    {'lcm': lcm, 'ros': ros}[sys.argv[1]](sys.argv[2:])
