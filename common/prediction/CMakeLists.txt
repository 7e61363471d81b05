# Behaviour models of dynamic obstacles (Sec. 6.4.1.2): the movement and interaction models the
# simulated obstacles execute, and the online predictors that fit them (Ceres).
mrnav_library(NAME prediction
  SOURCES behavior_models.cpp behavior_predictor.cpp predictor_fits.cpp
  PUBLIC_DEPS mrnav::planning mrnav::core
  PRIVATE_DEPS Ceres::ceres)
