# One library target per component, alias mrnav::<component>. Components are added in
# dependency order; a component directory owns its CMakeLists.txt.
set(MRNAV_COMMON_COMPONENTS core comm geometry splines qp collision map search planning prediction scenario metrics control recording dds)
foreach(component IN LISTS MRNAV_COMMON_COMPONENTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()
