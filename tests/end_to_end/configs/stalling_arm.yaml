# The short simulated run of the replay tests, its arm stalling from the 3rd
# push on while the file given as --set arm.stall_while=FILE exists; the
# watchdog gives an arm call 5 s.
extends: ../../replay/configs/short.yaml
pipeline: {plugin_timeout_s: {arm: 5}}
arm: {plugin: stalling_arm, arm: sim_arm, stall_from_push: 3}
sim_arm: {plugin: sim_arm, world: world}
