mrnav_unit_test(NAME prediction
  SOURCES behavior_models_test.cpp
  DEPS mrnav::prediction)
