# Fast DDS dependencies and IDL code generation. Included by idl/ and common/dds/; only those
# two directories (and what links mrnav::idl / mrnav::dds) ever see Fast DDS. Imported targets
# are directory-scoped, so every including directory runs the find_package calls (cached).

find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(OpenSSL REQUIRED)  # security.cpp checks credentials before Fast DDS reads them
find_package(Threads REQUIRED)

find_program(MRNAV_FASTDDSGEN fastddsgen)
if(NOT MRNAV_FASTDDSGEN)
  message(FATAL_ERROR
    "fastddsgen not found: the IDL types are generated at build time. Install the Debian "
    "packages with deploy/install-deps.sh (fastddsgen, default-jre-headless) or pass "
    "-DMRNAV_FASTDDSGEN=<path to fastddsgen>.")
endif()

# mrnav_generate_idl(OUT_SOURCES <var> OUT_DIR <dir> IDL_FILES <file.idl...>)
# Runs fastddsgen once over every IDL (fastddsgen regenerates included IDLs into the same folder,
# so one command per folder) into OUT_DIR at build time and returns the generated .cxx files.
# fastddsgen 2.3 needs -replace -cs (case-sensitive grammar), an existing -d folder and -t.
function(mrnav_generate_idl)
  cmake_parse_arguments(ARG "" "OUT_SOURCES;OUT_DIR" "IDL_FILES" ${ARGN})
  set(tmp_dir ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen_tmp)
  set(outputs)
  set(sources)
  set(idl_paths)
  foreach(idl IN LISTS ARG_IDL_FILES)
    get_filename_component(idl_path ${idl} ABSOLUTE)
    get_filename_component(stem ${idl} NAME_WE)
    list(APPEND idl_paths ${idl_path})
    list(APPEND outputs ${ARG_OUT_DIR}/${stem}.h ${ARG_OUT_DIR}/${stem}.cxx
         ${ARG_OUT_DIR}/${stem}PubSubTypes.h ${ARG_OUT_DIR}/${stem}PubSubTypes.cxx)
    list(APPEND sources ${ARG_OUT_DIR}/${stem}.cxx ${ARG_OUT_DIR}/${stem}PubSubTypes.cxx)
  endforeach()
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${ARG_OUT_DIR} ${tmp_dir}
    COMMAND ${MRNAV_FASTDDSGEN} -replace -cs -d ${ARG_OUT_DIR} -t ${tmp_dir}
            -I ${CMAKE_CURRENT_SOURCE_DIR} ${idl_paths}
    DEPENDS ${idl_paths}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    COMMENT "fastddsgen: generating MRNAV message types"
    VERBATIM)
  set(${ARG_OUT_SOURCES} ${sources} PARENT_SCOPE)
endfunction()
