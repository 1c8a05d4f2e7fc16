# Task scorers: Θ for one candidate support change from its factors.
#   product           the method's: product of the factors (volumetric next-best-view style)
#   information_gain  unseen surface the change would reveal, weighted by its chance of success
aom_add_plugin(aom_task_scorers SOURCES task_scorers.cpp)
