# Behaviour predictor process (Sec. 6.4.1.2, App. C): per robot, fits the behaviour models of
# every sensed dynamic obstacle and publishes BehaviorPredictions (docs/prediction.md).
mrnav_library(NAME behavior_predictor_service
  INCLUDE_ROOT ${PROJECT_SOURCE_DIR}/services
  SOURCES behavior_predictor_service.cpp
  PUBLIC_DEPS mrnav::service mrnav::prediction mrnav::dds_prediction mrnav::dds
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
mrnav_executable(NAME mrnav-behavior-predictor SOURCES main.cpp DEPS mrnav::behavior_predictor_service)
