# part of extends_cycle.yaml
extends: ../extends_cycle.yaml
