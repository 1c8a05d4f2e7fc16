# run accepts name and root
run:
  nmae: trial
