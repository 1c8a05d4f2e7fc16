# plugin_paths is a list
plugin_paths: no_such_plugin_folder
