file(GLOB tool_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(tclvm ${tool_srcs})
target_link_libraries(tclvm PRIVATE tclvm_all Boost::program_options)
