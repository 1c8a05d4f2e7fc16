# an instance map needs a plugin key
camera:
  width: 100
# expect: {dir}/instance_without_plugin.yaml:2: camera: missing required key 'plugin'; add plugin: NAME (aom plugins lists the installed ones)
