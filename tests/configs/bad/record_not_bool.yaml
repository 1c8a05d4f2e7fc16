# record is true or false (as aom run --record)
record: yes
# expect: {dir}/record_not_bool.yaml:2: record: expected true or false, got 'yes'; write record: true to keep every frame and arm action in the run folder (as aom run --record), or record: false
