#!/usr/bin/env python3
"""python-can (Debian's python3-can) against our log reader and writer, every frame kind:
  1. python-can writes a candump .log (CanutilsLogWriter) and an .asc (ASCWriter) of the same
     messages (classic std/ext, FD with BRS/ESI, remote, error, empty, 64 bytes, Rx/Tx);
  2. `sftc-replay convert` reads each (our readers) and writes candump (our writer);
  3. python-can reads our output and must get the same frames it gets from its own files.
  4. python-can's BLFWriter file through our BLF reader, and our BLF and ASC writers (from
     python-can's .log) through python-can's BLFReader and ASCReader: the same frames.
  5. python-can's TRCWriter files (TRC 2.1 and 1.0) through our TRC reader: the frames python-can's
     TRCReader reads from them.
Also a hand-written candump file with the forms python-can does not write (9 fractional digits,
'.' separators, FD flags with FDF, remote frames with a length) goes through our writer and is read
by python-can as the same frames. Exit 0 ok, 1 mismatch, 77 python-can missing."""
import argparse
import os
import subprocess
import sys

try:
    import can
except ImportError:
    print("SKIP: python3-can is not installed (apt-get install -y python3-can)")
    sys.exit(77)


def messages():
    t = 1700000000.0
    out = [
        can.Message(timestamp=t, arbitration_id=0x123, is_extended_id=False, data=bytes([0, 0x11, 0xAA, 0xBB])),
        can.Message(timestamp=t + 0.000250, arbitration_id=0x1ABCDEF0, is_extended_id=True, data=bytes(range(8))),
        can.Message(timestamp=t + 0.000300, arbitration_id=0x7FF, is_extended_id=False, data=b""),
        can.Message(timestamp=t + 0.000400, arbitration_id=0x100, is_extended_id=False, is_fd=True,
                    bitrate_switch=True, data=bytes(range(24))),
        can.Message(timestamp=t + 0.000500, arbitration_id=0x100, is_extended_id=True, is_fd=True,
                    bitrate_switch=True, error_state_indicator=True, data=bytes(range(64))),
        can.Message(timestamp=t + 0.000600, arbitration_id=0x040, is_extended_id=False, is_fd=True,
                    bitrate_switch=False, data=bytes([1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12])),
        can.Message(timestamp=t + 0.000700, arbitration_id=0x321, is_extended_id=False, is_remote_frame=True, dlc=4),
        can.Message(timestamp=t + 0.000800, is_error_frame=True),
        can.Message(timestamp=t + 1.5, arbitration_id=0x001, is_extended_id=False, data=bytes([0xFF]), is_rx=False),
    ]
    return out


def key(msg, with_channel=True):
    """What 'the same frame' means: everything python-can reports about it (a remote frame's data
    is not part of it: python-can's BLFReader returns DLC zero bytes for one)."""
    k = (round(msg.timestamp * 1e6), msg.is_error_frame)
    if msg.is_error_frame:
        return k
    k += (msg.arbitration_id, msg.is_extended_id, msg.is_fd, msg.is_remote_frame, msg.dlc,
          b"" if msg.is_remote_frame else bytes(msg.data), msg.is_rx)
    if msg.is_fd:
        k += (msg.bitrate_switch, msg.error_state_indicator)
    if with_channel:
        k += (msg.channel,)
    return k


def same(name, theirs, ours, with_channel=True):
    a = [key(m, with_channel) for m in theirs]
    b = [key(m, with_channel) for m in ours]
    if a != b:
        print(f"{name}: python-can reads different frames from our log")
        for x, y in zip(a, b):
            if x != y:
                print(f"  theirs {x}\n  ours   {y}")
        if len(a) != len(b):
            print(f"  {len(a)} frames vs {len(b)}")
        return False
    print(f"{name}: python-can reads the same {len(a)} frames from our log")
    return True


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--replay", required=True, help="the sftc-replay binary")
    parser.add_argument("--work", required=True)
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)
    ok = True

    # 1-3: python-can's .log and .asc through our reader and writer.
    pc_log = os.path.join(args.work, "python-can.log")
    pc_asc = os.path.join(args.work, "python-can.asc")
    for path, writer in ((pc_log, can.CanutilsLogWriter), (pc_asc, can.ASCWriter)):
        w = writer(path)
        for m in messages():
            w.on_message_received(m)
        w.stop()
    for source in (pc_log, pc_asc):
        ours = source + ".ours.log"
        subprocess.run([args.replay, "convert", source, ours], check=True)
        theirs = list(can.LogReader(source))
        mine = list(can.CanutilsLogReader(ours))
        if source.endswith(".asc"):
            # ASC numbers channels from 1 and has no interface names: compare without channel.
            # python-can's ASCReader reads a CAN FD frame of 0 bytes as a remote frame (its
            # ASCWriter writes such a frame with data length 0); there is none in messages().
            ok = same(os.path.basename(source), theirs, mine, with_channel=False) and ok
        else:
            ok = same(os.path.basename(source), theirs, mine) and ok

    # BLF and ASC both ways: python-can's BLFWriter file through our reader (to candump), and our
    # BLF and ASC writers (from python-can's .log) through python-can's readers.
    pc_blf = os.path.join(args.work, "python-can.blf")
    w = can.BLFWriter(pc_blf)
    for m in messages():
        w.on_message_received(m)
    w.stop()
    ours = pc_blf + ".ours.log"
    subprocess.run([args.replay, "convert", pc_blf, ours], check=True)
    # BLF numbers channels from 1 and has no interface names: compare without channel.
    ok = same("python-can.blf", list(can.BLFReader(pc_blf)), list(can.CanutilsLogReader(ours)), False) and ok
    theirs = list(can.LogReader(pc_log))
    for suffix, reader in ((".blf", can.BLFReader), (".asc", can.ASCReader)):
        ours = pc_log + ".ours" + suffix
        subprocess.run([args.replay, "convert", pc_log, ours], check=True)
        mine = list(reader(ours))  # our ASC times are the log's own (absolute), as python-can reads them
        ok = same("our " + suffix[1:] + " of python-can.log", theirs, mine, False) and ok

    # TRC: python-can's TRCWriter (versions 2.1 and 1.0; it writes classic data frames only and
    # skips the rest) through our reader must give the frames python-can's TRCReader gets.
    for version in ("V2_1", "V1_0"):
        pc_trc = os.path.join(args.work, f"python-can-{version}.trc")
        w = can.TRCWriter(pc_trc)
        w.file_version = can.io.trc.TRCFileVersion[version]
        for m in messages():
            w.on_message_received(m)
        w.stop()
        ours = pc_trc + ".ours.log"
        subprocess.run([args.replay, "convert", pc_trc, ours], check=True)
        theirs = list(can.TRCReader(pc_trc))
        if len(theirs) < 4:
            print(f"{pc_trc}: python-can reads only {len(theirs)} frames back")
            ok = False
        # TRC has bus numbers, not interface names: compare without channel.
        ok = same(os.path.basename(pc_trc), theirs, list(can.CanutilsLogReader(ours)), False) and ok

    # The candump forms python-can does not write, through our writer.
    hand = os.path.join(args.work, "forms.log")
    with open(hand, "w", encoding="ascii") as f:
        f.write("# comment line\n\n"
                "(0000000012.123456789) vcan0 100#11.22.33\n"
                "(0000000012.200000) vcan0 100##5AABB R\n"
                "(0000000012.300000) vcan1 123#R4 T\n"
                "(0000000012.400000) vcan0 20000080#0000000000000000\n")
    ours = hand + ".ours.log"
    subprocess.run([args.replay, "convert", hand, ours], check=True)
    with open(ours, encoding="ascii") as f:
        written = f.read()
    want = ("(0000000012.123456789) vcan0 100#112233\n"
            "(0000000012.200000) vcan0 100##1AABB R\n"
            "(0000000012.300000) vcan1 123#R4 T\n"
            "(0000000012.400000) vcan0 20000080#0000000000000000\n")
    if written != want:
        print(f"{ours}: our writer wrote\n{written}expected\n{want}")
        ok = False
    got = [key(m) for m in can.CanutilsLogReader(ours)]
    expect = [
        (12123457, False, 0x100, False, False, False, 3, bytes([0x11, 0x22, 0x33]), True, "vcan0"),
        (12200000, False, 0x100, False, True, False, 2, bytes([0xAA, 0xBB]), True, True, False, "vcan0"),
        (12300000, False, 0x123, False, False, True, 4, b"", False, "vcan1"),
        (12400000, True),
    ]
    if got != expect:
        print(f"{ours}: python-can reads {got}, expected {expect}")
        ok = False
    else:
        print(f"{os.path.basename(hand)}: python-can reads our writer's 9-digit, FD-flag, remote and error lines")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
