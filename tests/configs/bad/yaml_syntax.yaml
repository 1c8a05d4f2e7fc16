# a flow map that is never closed
camera: {plugin: fixture_camera, width: 100
arm: {plugin: fixture_arm}
# expect: {dir}/yaml_syntax.yaml:3: YAML syntax error: end of map flow not found
