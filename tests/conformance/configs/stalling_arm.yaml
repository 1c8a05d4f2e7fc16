# The stalling arm wraps the fixture arm and, by default, never stalls.
arm: {plugin: stalling_arm, arm: inner}
inner: {plugin: fixture_arm}
