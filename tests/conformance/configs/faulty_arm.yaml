# The fault-injecting arm wraps the fixture arm; every rate is 0 by default.
arm: {plugin: faulty_arm, arm: inner}
inner: {plugin: fixture_arm}
