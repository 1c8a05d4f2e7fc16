# ${VAR:-default} falls back when the variable is unset.
arm:
  plugin: ${AOM_TEST_ARM_PLUGIN_THAT_IS_NOT_SET:-fixture_arm}
two_arms_differ:
  plugin: logging_arm
  reach: 1.2
