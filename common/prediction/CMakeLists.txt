# Behaviour models of dynamic obstacles (Sec. 6.4.1.2): the movement and interaction models the
# simulated obstacles execute and the predictors hypothesise.
mrnav_library(NAME prediction
  SOURCES behavior_models.cpp
  PUBLIC_DEPS mrnav::planning mrnav::core)
