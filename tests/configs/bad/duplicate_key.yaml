# the same instance twice
camera: {plugin: fixture_camera}
camera: {plugin: fixture_camera, width: 200}
# expect: {dir}/duplicate_key.yaml:3: camera: duplicate key (first set at line 2); keep one
