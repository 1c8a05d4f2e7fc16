# a config is a map, not a list
- camera
- arm
# expect: {dir}/root_not_map.yaml:2: a config must be a map of keys (instances and settings); got a list
