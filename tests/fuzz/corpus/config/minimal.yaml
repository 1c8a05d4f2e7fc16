# One instance, everything else defaulted.
arm: {plugin: fixture_arm}
