#!/usr/bin/env python3
"""Rewrite a candump log with python-can: read it with can.LogReader, write it with can.Logger to a
.log (CanutilsLogWriter) and an .asc (ASCWriter). Exit 77 when python-can is not installed.
Usage: python_can_rewrite.py IN.log OUT.log OUT.asc"""
import sys

try:
    import can
except ImportError:
    print("SKIP: python3-can is not installed (apt-get install -y python3-can)")
    sys.exit(77)

source, out_log, out_asc = sys.argv[1:4]
messages = list(can.LogReader(source))
for path in (out_log, out_asc):
    logger = can.Logger(path)
    for message in messages:
        logger.on_message_received(message)
    logger.stop()
print(f"python-can rewrote {len(messages)} frames to {out_log} and {out_asc}")
