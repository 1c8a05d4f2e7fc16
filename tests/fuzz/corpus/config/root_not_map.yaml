# a config is a map, not a list
- camera
- arm
