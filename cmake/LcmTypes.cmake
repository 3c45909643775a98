# hbmpc_add_lcm_types(<target> PACKAGE <pkg> FILES <a.lcm> ... [CPP_ONLY])
#
# Generates C++ headers with lcm-gen at build time into ${CMAKE_CURRENT_BINARY_DIR}/cpp and exposes
# them as the INTERFACE library <target>. When a JDK is present (and CPP_ONLY is not given) it also
# builds <target>_jar, a jar of the same types (same .lcm files, hence the same fingerprints) for
# lcm-spy and Java tools, into ${PROJECT_BINARY_DIR}/share/java/<target>.jar = ${<target>_JAR}.
function(hbmpc_add_lcm_types target)
  cmake_parse_arguments(ARG "CPP_ONLY" "PACKAGE" "FILES" ${ARGN})
  set(cpp_dir ${CMAKE_CURRENT_BINARY_DIR}/cpp)
  set(java_dir ${CMAKE_CURRENT_BINARY_DIR}/java)
  set(headers "")
  set(java_sources "")
  set(lcm_files "")
  # lcm-gen writes package a.b into the folder a/b.
  string(REPLACE "." "/" package_dir ${ARG_PACKAGE})
  foreach(file IN LISTS ARG_FILES)
    get_filename_component(abs ${file} ABSOLUTE)
    get_filename_component(type ${file} NAME_WE)
    list(APPEND lcm_files ${abs})
    list(APPEND headers ${cpp_dir}/${package_dir}/${type}.hpp)
    list(APPEND java_sources ${java_dir}/${package_dir}/${type}.java)
  endforeach()

  add_custom_command(
    OUTPUT ${headers}
    COMMAND ${LCM_GEN} --cpp --cpp-hpath ${cpp_dir} ${lcm_files}
    DEPENDS ${lcm_files}
    COMMENT "lcm-gen --cpp: ${ARG_PACKAGE}"
    VERBATIM)
  add_custom_target(${target}_cpp_gen DEPENDS ${headers})
  add_library(${target} INTERFACE)
  add_dependencies(${target} ${target}_cpp_gen)
  target_include_directories(${target} SYSTEM INTERFACE ${cpp_dir})
  target_link_libraries(${target} INTERFACE lcm_lib)

  if(ARG_CPP_ONLY)
    return()
  endif()
  if(Java_JAVAC_EXECUTABLE AND Java_JAR_EXECUTABLE AND LCM_JAR)
    set(jar ${PROJECT_BINARY_DIR}/share/java/${target}.jar)
    set(classes ${CMAKE_CURRENT_BINARY_DIR}/java_classes)
    add_custom_command(
      OUTPUT ${jar}
      COMMAND ${CMAKE_COMMAND} -E rm -rf ${java_dir} ${classes}
      COMMAND ${LCM_GEN} --java --jpath ${java_dir} ${lcm_files}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${classes} ${PROJECT_BINARY_DIR}/share/java
      COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -cp ${LCM_JAR} -d ${classes} ${java_sources}
      COMMAND ${Java_JAR_EXECUTABLE} cf ${jar} -C ${classes} .
      DEPENDS ${lcm_files}
      COMMENT "lcm-gen --java and javac: ${target}.jar"
      VERBATIM)
    add_custom_target(${target}_jar ALL DEPENDS ${jar})
    install(FILES ${jar} DESTINATION share/java)
    set(${target}_JAR ${jar} CACHE INTERNAL "Jar of the ${ARG_PACKAGE} LCM types")
  else()
    unset(${target}_JAR CACHE)
    message(STATUS "hbmpc: no JDK or lcm.jar (default-jdk, liblcm-java): skipping the lcm-spy types jar")
  endif()
endfunction()

# hbmpc_add_lcm_wire_schemas(<target> GENERATOR <exe target> PACKAGE <pkg> FILES <a.lcm> ...)
#
# Runs the schema generator (built first, as a host tool) over the same .lcm files to produce
# ${CMAKE_CURRENT_BINARY_DIR}/wire/<pkg>/wire_schemas.h: the wire layout tables the wire check walks.
# Exposed as the INTERFACE library <target>. Regenerated whenever a .lcm file or the generator changes,
# so the tables cannot drift from the C++ and Java types.
function(hbmpc_add_lcm_wire_schemas target)
  cmake_parse_arguments(ARG "" "GENERATOR;PACKAGE" "FILES" ${ARGN})
  set(include_dir ${CMAKE_CURRENT_BINARY_DIR}/wire)
  set(header ${include_dir}/${ARG_PACKAGE}/wire_schemas.h)
  set(lcm_files "")
  foreach(file IN LISTS ARG_FILES)
    get_filename_component(abs ${file} ABSOLUTE)
    list(APPEND lcm_files ${abs})
  endforeach()
  add_custom_command(
    OUTPUT ${header}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${include_dir}/${ARG_PACKAGE}
    COMMAND $<TARGET_FILE:${ARG_GENERATOR}> ${header} ${lcm_files}
    DEPENDS ${ARG_GENERATOR} ${lcm_files}
    COMMENT "wire schemas: ${ARG_PACKAGE}"
    VERBATIM)
  add_custom_target(${target}_gen DEPENDS ${header})
  add_library(${target} INTERFACE)
  add_dependencies(${target} ${target}_gen)
  target_include_directories(${target} INTERFACE ${include_dir})
endfunction()
