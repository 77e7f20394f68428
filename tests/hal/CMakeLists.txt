# HAL tests (in-memory bus, loopback transport, SocketCAN where AF_CAN exists).
