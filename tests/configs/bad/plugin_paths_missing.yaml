# a plugin folder that does not exist
plugin_paths: [no_such_plugin_folder]
# expect: {dir}/plugin_paths_missing.yaml:2: plugin_paths[0]: folder 'no_such_plugin_folder' does not exist (looked for {absdir}/no_such_plugin_folder); relative paths resolve against the config file's folder
