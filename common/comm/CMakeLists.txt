# The communication model of Sec. 5.6.3 / Sec. 6.4.1.5 without any middleware: seeded message
# fates (drop, delay) and a simulated best-effort broadcast medium for the batch lab.
mrnav_library(NAME comm
  SOURCES link_impairment.cpp
  PUBLIC_DEPS mrnav::core)
