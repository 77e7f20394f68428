#!/usr/bin/env python3
"""Worst-case CAN bus load of a DBC, with bit stuffing.

Usage: tools/busload.py DBC [--bitrate BPS] [--fd-data-bitrate BPS] [--max-load PERCENT]

Per frame: worst-case bits on the wire, frames/s from GenMsgCycleTime, bus time per second.
Exit 1 when the total exceeds --max-load (default 50 %), 2 on a bad DBC (a frame without a cycle
time, or too long for its format).

Classic CAN, 11-bit id, n data bytes (the usual worst-case formula, e.g. Davis, Burns, Bril,
Lukkien, "CAN schedulability analysis: refuted, revisited and revised", 2007, without the 3-bit
interframe space):
    bits = 8n + 44 + floor((34 + 8n - 1) / 4)
CAN FD, 11-bit id, bit rate switch (BRS) to the data rate, n bytes (ISO 11898-1:2015):
    nominal-rate bits: SOF, id 11, RRS, IDE, FDF, res, BRS = 17, their worst-case stuff bits
        floor((17 - 1) / 4) = 4, ACK slot + ACK delimiter 2, EOF 7, interframe space 3   -> 33
    data-rate bits:    ESI + DLC 5, data 8n, remaining dynamic stuff bits
        floor((17 + 5 + 8n - 1) / 4) - 4, stuff count 4 + CRC (17 bits for n <= 16, 21 above)
        + fixed stuff bits (one before the stuff count and one after every 4th bit:
        6 for CRC-17, 7 for CRC-21), CRC delimiter 1
    time = 33 / bitrate + data_bits / fd_data_bitrate
Bit rates default to the DBC's global "Baudrate" / "BaudrateCANFD" attributes, else 1 Mbit/s and
2 Mbit/s. A DBC is treated as CAN FD when BusType is "CAN FD" or a frame's VFrameFormat ends in _FD.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "tests", "firmware", "protocol"))
import dbc_reader  # noqa: E402  (the project's one DBC parser)

FD_LENGTHS = (0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64)


def classic_bits(n_bytes):
    return 8 * n_bytes + 44 + (34 + 8 * n_bytes - 1) // 4


def fd_bits(n_bytes):
    """(nominal-rate bits, data-rate bits) of a worst-case stuffed CAN FD frame with BRS."""
    arbitration = 17
    arbitration_stuff = (arbitration - 1) // 4
    nominal = arbitration + arbitration_stuff + 2 + 7 + 3
    dynamic_stuff = (arbitration + 5 + 8 * n_bytes - 1) // 4 - arbitration_stuff
    crc_field = 4 + 17 + 6 if n_bytes <= 16 else 4 + 21 + 7
    data = 5 + 8 * n_bytes + dynamic_stuff + crc_field + 1
    return nominal, data


def main(argv=None):
    parser = argparse.ArgumentParser(
        description="Worst-case CAN / CAN FD bus load of a DBC (bit stuffing included).",
        epilog="Formulas: see the header of this script.")
    parser.add_argument("dbc", help="DBC file (e.g. sil/protocol/suspension.dbc)")
    parser.add_argument("--bitrate", type=int, help="(arbitration) bit rate [bit/s]; "
                        "default: the DBC's Baudrate, else 1000000")
    parser.add_argument("--fd-data-bitrate", type=int, help="CAN FD data-phase bit rate [bit/s]; "
                        "default: the DBC's BaudrateCANFD, else 2000000")
    parser.add_argument("--max-load", type=float, default=50.0,
                        help="fail (exit 1) above this load [%%] (default 50)")
    args = parser.parse_args(argv)

    with open(args.dbc, encoding="utf-8") as handle:
        database = dbc_reader.parse(handle.read())
    attributes = database["attributes"]
    bus_is_fd = str(attributes.get("BusType", "CAN")).upper().replace(" ", "") == "CANFD"
    bitrate = args.bitrate or int(attributes.get("Baudrate", 1000000))
    data_bitrate = args.fd_data_bitrate or int(attributes.get("BaudrateCANFD", 2000000))

    total_s_per_s = 0.0
    fd_used = False
    print(f"{'frame':<14}{'id':>7}{'bytes':>6}{'fmt':>6}{'cycle ms':>9}{'bits':>12}"
          f"{'us/frame':>10}{'frames/s':>10}{'load %':>8}")
    for message in database["messages"]:
        cycle_ms = message["cycle_time_ms"]
        if not cycle_ms:
            print(f"busload: {message['name']} has no GenMsgCycleTime", file=sys.stderr)
            return 2
        if message["extended"]:
            print(f"busload: {message['name']} has an extended id (formulas are for 11-bit ids)",
                  file=sys.stderr)
            return 2
        n_bytes = message["length"]
        is_fd = message["fd"] or bus_is_fd
        if is_fd:
            fd_used = True
            if n_bytes not in FD_LENGTHS:
                print(f"busload: {message['name']}: {n_bytes} bytes is no CAN FD length",
                      file=sys.stderr)
                return 2
            nominal, data = fd_bits(n_bytes)
            frame_s = nominal / bitrate + data / data_bitrate
            bits_text = f"{nominal}+{data}"
        else:
            if n_bytes > 8:
                print(f"busload: {message['name']}: {n_bytes} bytes needs CAN FD", file=sys.stderr)
                return 2
            bits = classic_bits(n_bytes)
            frame_s = bits / bitrate
            bits_text = str(bits)
        frames_per_s = 1000.0 / cycle_ms
        load = frame_s * frames_per_s
        total_s_per_s += load
        print(f"{message['name']:<14}{message['id']:>#7x}{n_bytes:>6}{'FD' if is_fd else 'CAN':>6}"
              f"{cycle_ms:>9g}{bits_text:>12}{frame_s * 1e6:>10.1f}{frames_per_s:>10.0f}"
              f"{100.0 * load:>8.2f}")
    total_percent = 100.0 * total_s_per_s
    rates = f"{bitrate / 1e3:g} kbit/s" + (f" arbitration, {data_bitrate / 1e3:g} kbit/s data"
                                           if fd_used else "")
    verdict = "ok" if total_percent <= args.max_load else "OVER BUDGET"
    print(f"total load {total_percent:.2f} % at {rates} (worst-case stuffing; limit "
          f"{args.max_load:g} %): {verdict}")
    return 0 if total_percent <= args.max_load else 1


if __name__ == "__main__":
    sys.exit(main())
