# NatNet client: connection to OptiTrack Motive (shared/spec/natnet.md; docs/natnet.md).
# Documented in docs/configuration.md ("natnet.yaml").

server: 127.0.0.1              # IPv4 address of the Motive host (frames from other hosts are ignored)
local_interface: 0.0.0.0       # IPv4 of the local interface to bind and join multicast on (0.0.0.0 = any)
command_port: 1510             # Motive's command port (NATNET_DEFAULT_PORT_COMMAND) [1]
data_port: 1511                # Motive's data port (NATNET_DEFAULT_PORT_DATA) [1]
transport: multicast           # multicast | unicast (Motive's streaming "Transmission Type")
multicast_group: 239.255.42.99 # Motive's default multicast group
bitstream: server              # server | 3.0 | 3.1 | 4.0 | 4.1: version to request (unicast only)
timeouts:
  connect: 2.0                 # give up the handshake (no NAT_SERVERINFO) after [s]
  connect_retry: 0.5           # resend NAT_CONNECT / the bitstream request every [s]
  keepalive_interval: 1.0      # NAT_KEEPALIVE period in unicast (PacketClient: within 2 s) [s]
  echo_interval: 0.25          # NAT_ECHOREQUEST period for the clock sync (Motive's own: 0.25) [s]
  stream: 1.0                  # no frame for this long: stream lost, counted, reconnect [s]
max_datagrams_per_poll: 256    # bound of the receive loop of one poll() call [1]
coordinates:                   # r_robot = R·(scale·r_motive) + offset
  robot_x: x                   # robot x (right, as the thrower sees the board) = this Motive axis
  robot_y: y                   # robot y (up) = Motive's y in its Y-up streaming frame
  robot_z: z                   # robot z (towards the thrower); x/y/z with optional '-', det(R) = +1
  offset: [0.0, -1.73, 0.0]    # Motive's origin in the robot frame: floor, 1.73 m below the bull [m]
  scale: 1.0                   # metres per Motive length unit (Motive streams metres) [m]
