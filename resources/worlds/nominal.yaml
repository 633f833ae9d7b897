# The simulated world that agrees exactly with the engine's configuration (resources/config):
# no deviation at all. The simulator of before issue 17, bit for bit. Format: docs/simulator.md
# "Worlds".
description: the configuration itself
