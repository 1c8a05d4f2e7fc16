# plugin_paths is a list
plugin_paths: no_such_plugin_folder
# expect: {dir}/plugin_paths_not_list.yaml:2: plugin_paths: expected a list of folders, like [../build/lib/aom/plugins]; got 'no_such_plugin_folder'
