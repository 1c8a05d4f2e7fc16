# plugin is a name, not a list
camera:
  plugin: [fixture_camera]
# expect: {dir}/plugin_not_string.yaml:3: camera.plugin: expected a plugin name; got a list
