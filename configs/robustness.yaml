# Robustness runs of the default job (issue 6): the milk box with randomised friction and push noise.
# for s in 1 2 3 4 5 6 7 8 9 10; do aom run configs/robustness.yaml --seed $s; done
# Each seed draws its own table and object friction and its own push offsets.
extends: default.yaml
run: {name: robustness}
world:
  friction_jitter: 0.2       # table (0.4) and object (0.5) friction each scaled by U(0.8, 1.2) per seed
arm:
  push_noise: 0.004          # m; every push contact offset by N(0, 4 mm) in x and y, as a real arm's calibration would
