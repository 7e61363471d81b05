mrnav_unit_test(NAME prediction
  SOURCES behavior_models_test.cpp behavior_predictor_test.cpp
  DEPS mrnav::prediction)
