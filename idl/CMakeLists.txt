# Generates the wire types of both vendors from the one IDL source at build time.
set(idl_source ${CMAKE_CURRENT_SOURCE_DIR}/cooperrisk.idl)

# Fast DDS: C++ types and TopicDataTypes. No -typeobject: a Fast DDS type that
# publishes a TypeObject stops interoperating with Cyclone (REFERENCE.md §8).
set(fastdds_out ${CMAKE_CURRENT_BINARY_DIR}/fastdds)
set(fastdds_generated
  ${fastdds_out}/cooperrisk.h ${fastdds_out}/cooperrisk.cxx
  ${fastdds_out}/cooperriskPubSubTypes.h ${fastdds_out}/cooperriskPubSubTypes.cxx)
add_custom_command(
  OUTPUT ${fastdds_generated}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${fastdds_out}
  COMMAND ${FASTDDSGEN} -replace -d ${fastdds_out} ${idl_source}
  DEPENDS ${idl_source}
  COMMENT "fastddsgen: generating Fast DDS types from cooperrisk.idl"
  VERBATIM)
add_library(cooperrisk_idl_fastdds STATIC ${fastdds_generated})
target_include_directories(cooperrisk_idl_fastdds SYSTEM PUBLIC ${fastdds_out})
target_link_libraries(cooperrisk_idl_fastdds PUBLIC fastcdr fastrtps)
set_target_properties(cooperrisk_idl_fastdds PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Cyclone DDS: C types and topic descriptors. -x final: every struct @final, so
# Cyclone keeps to XCDR1, which Fast DDS 2.9's fastcdr 1.0 reads.
set(cyclone_out ${CMAKE_CURRENT_BINARY_DIR}/cyclone)
add_custom_command(
  OUTPUT ${cyclone_out}/cooperrisk.c ${cyclone_out}/cooperrisk.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${cyclone_out}
  COMMAND ${IDLC} -x final -o ${cyclone_out} ${idl_source}
  DEPENDS ${idl_source}
  COMMENT "idlc: generating Cyclone DDS types from cooperrisk.idl"
  VERBATIM)
add_library(cooperrisk_idl_cyclone STATIC ${cyclone_out}/cooperrisk.c)
target_include_directories(cooperrisk_idl_cyclone SYSTEM PUBLIC ${cyclone_out})
target_link_libraries(cooperrisk_idl_cyclone PUBLIC CycloneDDS::ddsc)
set_target_properties(cooperrisk_idl_cyclone PROPERTIES POSITION_INDEPENDENT_CODE ON)
