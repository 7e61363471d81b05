# One test executable per library, mirroring common/ and sim/.
set(MRNAV_UNIT_SUITES core comm geometry splines qp collision map search planning scenario metrics lab control prediction dynamics dds recording record report service_kit)
foreach(suite IN LISTS MRNAV_UNIT_SUITES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
