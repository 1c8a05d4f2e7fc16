# fixture_registration takes no parameters
registration:
  plugin: fixture_registration
  max_iterations: 10
# expect: {dir}/no_parameters_plugin.yaml:4: registration.max_iterations: unknown key (plugin fixture_registration takes no parameters)
