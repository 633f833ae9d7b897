# NatNet server of the simulator (dartcatch-sim): the virtual Motive that streams the virtual
# cameras' frames to the engine's NatNet client (docs/natnet.md "Server"; shared/spec/natnet.md).
# The coordinates it sends are natnet.yaml's mapping inverted, so the client gets the robot frame
# back. Documented in docs/configuration.md ("natnet_server.yaml").

address: 127.0.0.1             # IPv4 the server binds to (loopback only by default)
command_port: 1510             # command port the client connects to (0 = ephemeral) [1]
transport: unicast             # unicast | multicast (Motive's "Transmission Type")
multicast_group: 239.255.42.99 # multicast destination group
data_port: 1511                # multicast destination port (natnet.yaml data_port) [1]
bitstream: "4.1"               # 3.0 | 3.1 | 4.0 | 4.1: streamed until a client asks for another
allow_bitstream_change: true   # honour the version in NAT_CONNECT and "Bitstream,M.m" requests
clock_frequency: 10000000      # server tick clock (Motive: QueryPerformanceFrequency) [ticks/s]
tick_offset: 1000.0            # server clock = simulation clock + this (Motive's clock never starts at 0) [s]
software_latency: 0.001        # CameraDataReceived → Transmit: Motive's processing time [s]
client_timeout: 5.0            # a unicast client not heard from for this long is dropped [s]
marker_size: 0.014             # marker diameter sent when the camera frame gives none [m]
