# The simulated robot (engine/sim). Units: SI.
plant_rate: 32000        # plant integration rate [Hz]; a whole multiple of controller.yaml's rate
