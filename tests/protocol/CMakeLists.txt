# Protocol tests (DBC vs codec, E2E CRC/alive counter, bus load).
