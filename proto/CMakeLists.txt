# Every proto/*.proto becomes part of one library, thinfsi_proto. Only the codec and case-loading
# files of each service include the generated headers; the numerics never do.
file(GLOB THINFSI_PROTOS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.proto)
add_library(thinfsi_proto STATIC)
target_sources(thinfsi_proto PRIVATE ${THINFSI_PROTOS})
protobuf_generate(TARGET thinfsi_proto LANGUAGE cpp
                  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(thinfsi_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(thinfsi_proto PUBLIC protobuf::libprotobuf)
set_target_properties(thinfsi_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
