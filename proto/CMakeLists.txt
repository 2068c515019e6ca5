# strider_proto: the wire. Protobuf schemas of every message and file format,
# the codec that decodes them with limits, and the ZeroMQ transport helpers.
# protoc runs from the project root so that every schema is named
# "proto/<file>.proto", as the imports name it.
set(STRIDER_PROTOS wire checkpoint tensorboard)
set(STRIDER_PROTO_SRCS)
foreach(p ${STRIDER_PROTOS})
  set(out ${PROJECT_BINARY_DIR}/proto/${p}.pb)
  add_custom_command(
    OUTPUT ${out}.cc ${out}.h
    COMMAND protobuf::protoc --cpp_out=${PROJECT_BINARY_DIR} -I ${PROJECT_SOURCE_DIR}
            ${PROJECT_SOURCE_DIR}/proto/${p}.proto
    DEPENDS ${p}.proto protobuf::protoc
    COMMENT "protoc proto/${p}.proto")
  list(APPEND STRIDER_PROTO_SRCS ${out}.cc)
endforeach()
# Generated code is not ours to warn about.
set_source_files_properties(${STRIDER_PROTO_SRCS} PROPERTIES COMPILE_OPTIONS "-w")

add_library(strider_proto ${STRIDER_PROTO_SRCS} a3c_messages.cc codec.cc convert.cc transport.cc
            curve_keys.cc descriptor_limit.cc security.cc)
target_include_directories(strider_proto PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
target_link_libraries(strider_proto PUBLIC protobuf::libprotobuf cppzmq strider_config)
