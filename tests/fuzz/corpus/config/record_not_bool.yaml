# record is true or false (as aom run --record)
record: yes
