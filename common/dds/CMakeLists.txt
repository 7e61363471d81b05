# The only library that includes Fast DDS or generated IDL headers (architecture.md, "Layers").
include(MrnavDds)

mrnav_library(NAME dds
  SOURCES
    link_model.cpp
    rtps_classify.cpp
    impaired_transport.cpp
    profiles.cpp
    participant.cpp
    endpoint.cpp
    samples.cpp
    validation.cpp
    conversions.cpp
    topic_types.cpp
    topics.cpp
    link_measurement.cpp
    clock.cpp
    sim_clock.cpp
    security.cpp
  PUBLIC_DEPS mrnav::core mrnav::comm mrnav::geometry mrnav::splines mrnav::idl fastrtps fastcdr
    Threads::Threads
  PRIVATE_DEPS tinyxml2::tinyxml2 OpenSSL::Crypto)

# Behaviour predictions <-> BehaviorPredictions samples (behavior_predictor, DREAM planner).
mrnav_library(NAME dds_prediction
  SOURCES behavior_conversions.cpp
  PUBLIC_DEPS mrnav::dds mrnav::prediction)
