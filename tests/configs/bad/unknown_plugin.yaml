# a misspelt plugin name
camera:
  plugin: fixture_camra
# expect: {dir}/unknown_plugin.yaml:3: camera.plugin: unknown plugin 'fixture_camra'; did you mean 'fixture_camera'? (aom plugins lists the installed ones)
