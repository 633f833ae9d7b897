# Flight recorder: one HDF5 file per throw + session.csv (docs/log-format.md).
# Documented in docs/configuration.md ("recorder.yaml"). The folder is chosen at start (CLI/GUI).

rings:                 # bounded single-producer rings between the control thread and the logger
  cycles: 32768        # control cycles queued at most (8 kHz: 4 s) [samples]
  frames: 2048         # camera frames queued at most (360 Hz: 5.7 s) [samples]
  events: 1024         # events queued at most [samples]
file:
  chunk_rows: 4096     # rows per HDF5 write batch and largest chunk (chunks are ≤ 64 KiB) [rows]
  compression: 1       # deflate level (0 = off, 1 fast … 9 small), with the shuffle filter [1]
  fsync: true          # fsync each file and the folder before the rename (power loss) [bool]
drain_period: 0.005    # the logger thread polls the rings every [s]
replay:
  prediction_lead_time: 0.150  # replay reports the impact predicted this long before impact [s]
