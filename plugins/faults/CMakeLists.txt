# Fault injection (issue 20): decorators that wrap any camera or arm of the
# config and make it misbehave at seeded rates; what they did goes to the run
# folder's faults.jsonl, for evaluation only.
aom_add_plugin(aom_faults SOURCES faulty_camera.cpp faulty_arm.cpp)
