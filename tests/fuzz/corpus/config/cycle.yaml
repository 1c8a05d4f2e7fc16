pipeline:
  max_loops: ${LOOPS:-2}
  plugin_timeout_s: {arm: 30, mesher: 600}
plugin_paths: [plugins]
extends: main.yaml
