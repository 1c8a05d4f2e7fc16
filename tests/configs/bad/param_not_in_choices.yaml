# a string restricted to choices
camera:
  plugin: fixture_camera
  background: tabel
# expect: {dir}/param_not_in_choices.yaml:4: camera.background: 'tabel' is not one of: table, none; did you mean 'table'?
