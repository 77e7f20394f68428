# The SIL rig, bottom to top (README "Layout"): canlog (CAN log formats and the DBC reader, on the
# frame type only), experiment (scenarios, controller set-up, the in-process run, traces, metrics),
# bus (the plant's side of the bus, the real-time loops, fault injection, the process harness),
# report (what a run and a campaign write), cli (sftc-sil and the bus processes' mains) and replay
# (sftc-replay). Host code: exceptions stop at the command-line layer (cli, replay's main).
find_package(Threads REQUIRED)

add_subdirectory(canlog)
add_subdirectory(experiment)
add_subdirectory(bus)
add_subdirectory(report)
add_subdirectory(campaign)
add_subdirectory(cli)
add_subdirectory(replay)
