# A variant of the default job: only what differs is written.
extends: ../../../configs/default.yaml
seed: 11
camera:
  width: 320
  height: 240
