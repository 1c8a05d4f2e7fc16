# tests/replay/configs/short.yaml with the manual arm in front of the sim arm:
# every push and support change is drawn, described and answered from the
# file the test writes (arm.answers), and the sim arm carries out the ones
# answered ok, as a robot would after a person checked its plan.
extends: ../../replay/configs/short.yaml
run: {name: manual_short}
arm: {plugin: manual, camera: camera, robot: robot, timeout_s: 10}   # answers: set by the test
robot: {plugin: sim_arm, world: world}
