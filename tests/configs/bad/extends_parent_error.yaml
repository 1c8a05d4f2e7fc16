# the problem is in the parent file and is reported there
extends: parts/base_with_bad_width.yaml
arm: {plugin: fixture_arm}
# expect: {dir}/parts/base_with_bad_width.yaml:4: camera.width: 1 is out of range [16, 4096] px
