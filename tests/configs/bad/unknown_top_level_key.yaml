# a misspelt setting
seeed: 3
# expect: {dir}/unknown_top_level_key.yaml:2: seeed: unknown top-level key; did you mean 'seed'? (top-level keys are extends, plugin_paths, seed, record, run, pipeline, and instances: maps with a 'plugin' key)
